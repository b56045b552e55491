"""``moored_body.tui``: the Textual terminal UI (``moored-body-tui``, ``moored-body tui``).

Importing this package imports nothing heavy; the app is :class:`moored_body.tui.app.MooredBodyApp`.
"""
