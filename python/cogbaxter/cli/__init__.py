"""The ``cogbaxter`` command line: argument parsing and output only.

One module per command (:mod:`.run`, :mod:`.listing`, :mod:`.bench`, :mod:`.tr`) and per
scenario of ``cogbaxter run`` (:mod:`.parking`, :mod:`.towers`, :mod:`.world`); each parses
its arguments (with the checked types of :mod:`.arguments`), calls the library function that
does the work and prints the result. What a scenario builds and runs lives in the libraries
(:mod:`cogbaxter.scenarios`, :mod:`cogbaxter.examples`).
"""

from cogbaxter.cli.main import main

__all__ = ["main"]
