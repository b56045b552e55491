"""The studies layer: study definitions (TOML), one module per analysis (``analyses``), the runner (serial, local
processes, Dask; checkpoints) and the HDF5 archive.  Depends on the physics layers below.
"""
