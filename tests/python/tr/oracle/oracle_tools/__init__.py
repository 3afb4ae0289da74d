"""Tools that record golden TeleoR traces with the reference implementation.

A Pedro client (``pedro``), a term reader and writer (``terms``), a scripted symbolic blocks
world (``world``), a driver for the reference agent (``agent``), the recorded runs (``runs``) and
the recorder itself (``record``). Nothing here builds the reference; the recorder is pointed at
an existing installation.
"""
