"""cogbaxter: cognitive hierarchies of symbolic and sub-symbolic nodes.

An implementation of Clark et al., "A Framework for Integrating Symbolic and Sub-symbolic
Representations" (IJCAI 2016): the formalism as a library (:mod:`cogbaxter.hierarchy`) and
its Baxter blocks-world instantiation in simulation.

Importing this package loads nothing compiled; the C++ core is loaded by the modules that
need it (``cogbaxter.kinematics``, ``cogbaxter.vision``, ``cogbaxter.spatial``).
"""

from cogbaxter.errors import CogbaxterError, SourceError

__version__ = "0.1.0"
__all__ = ["CogbaxterError", "SourceError", "__version__"]
