"""Writes the typing stubs of a freshly built cogbaxter._core with pybind11-stubgen.

Run by the build (cpp/CMakeLists.txt) after every link of the extension:
``python stubgen.py <extension file> <source python/ folder> <output folder>``. The stubs are
generated from the compiled module itself, one ``.pyi`` per submodule, so they cannot drift
from it; they are installed beside the extension and never edited by hand.
"""

import importlib.util
import sys
from importlib.machinery import ExtensionFileLoader

from pybind11_stubgen import main

extension, source, output = sys.argv[1:4]
# The extension imports cogbaxter.errors (its exceptions derive from CogbaxterError).
sys.path.insert(0, source)
name = "cogbaxter._core"
loader = ExtensionFileLoader(name, extension)
spec = importlib.util.spec_from_loader(name, loader)
assert spec is not None
module = importlib.util.module_from_spec(spec)
sys.modules[name] = module
loader.exec_module(module)
sys.argv = [
    "pybind11-stubgen",
    name,
    "--output-dir",
    output,
    # Any error fails the build, except two kinds of default value whose repr pybind11 gives
    # in its own words: enums of a submodule (placed here), and structs (written as `...`).
    "--exit-code",
    "--enum-class-locations",
    f"BodyKind|Shape:{name}.spatial",
    "--ignore-invalid-expressions",
    r"<cogbaxter\._core\.\w+\.\w+ object at 0x[0-9a-f]+>",
]
main()
