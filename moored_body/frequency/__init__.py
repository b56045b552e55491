"""The frequency-domain layer: RAOs with equivalent-linearised drag (Eqs. 5-11), natural frequencies, and the
irregular-sea statistics (Eq. 12).  Depends on :mod:`moored_body.model`.
"""

from .rao import RAO, NaturalFrequencies, natural_frequencies, rao
from .seaway import Seaway, significant

__all__ = ["RAO", "NaturalFrequencies", "natural_frequencies", "rao", "Seaway", "significant"]
