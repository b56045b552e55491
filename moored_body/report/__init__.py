"""The report layer: the DTNSRDC report's case set, its tables as package data, the summary of its stated
numbers beside ours, and its figures.  Depends on studies and the physics layers.
"""
