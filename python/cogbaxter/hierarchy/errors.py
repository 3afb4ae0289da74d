"""Errors of the formalism: a malformed hierarchy, or a value outside a node's language."""

from cogbaxter.errors import CogbaxterError


class HierarchyError(CogbaxterError, ValueError):
    """A cognitive hierarchy violates Definition 2 (the message names the nodes involved)."""


class LanguageError(CogbaxterError, ValueError):
    """A node produced or received a value outside its cognitive language (Definition 1),
    or one of its partial functions was applied outside the inputs it defines."""
