"""``python -m cogbaxter.cli``: the same as the ``cogbaxter`` console script."""

from cogbaxter.cli.main import entry

entry()
