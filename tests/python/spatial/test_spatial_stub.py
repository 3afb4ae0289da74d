"""spatial.pyi names exactly what the compiled module provides, with the same parameters."""

import ast
import enum
import inspect
import re
from pathlib import Path

import pytest

from cogbaxter import spatial

STUB = Path(spatial.__file__).with_suffix(".pyi")
CLASSES = {
    node.name: node
    for node in ast.parse(STUB.read_text(encoding="utf-8")).body
    if isinstance(node, ast.ClassDef)
}


def stub_members(cls: ast.ClassDef) -> dict[str, ast.FunctionDef]:
    return {f.name: f for f in cls.body if isinstance(f, ast.FunctionDef)}


def runtime_parameters(function: object) -> list[str]:
    """Parameter names from pybind11's signature line, keyword-only marker included."""
    line = (function.__doc__ or "").splitlines()[0]
    inside = line[line.index("(") + 1 : line.rindex(") ->")]
    names, depth, start = [], 0, 0
    for i, c in enumerate(inside + ","):
        depth += c in "([{"
        depth -= c in ")]}"
        if c == "," and depth == 0:
            names.append(re.match(r"\s*(\*|\w+)", inside[start:i]).group(1))
            start = i + 1
    return [n for n in names if n != "self"]


def stub_parameters(function: ast.FunctionDef) -> list[str]:
    args = function.args
    names = [a.arg for a in args.posonlyargs + args.args if a.arg != "self"]
    if args.kwonlyargs:
        names += ["*", *(a.arg for a in args.kwonlyargs)]
    return names


def test_stub_lists_every_public_name():
    assert set(CLASSES) == set(spatial.__all__)


@pytest.mark.parametrize("name", sorted(CLASSES))
def test_stub_class_matches_the_runtime(name):
    runtime = getattr(spatial, name)
    if issubclass(runtime, enum.Enum):
        stub_values = {
            t.id: node.value.value
            for node in CLASSES[name].body
            if isinstance(node, ast.Assign)
            for t in node.targets
        }
        assert stub_values == {m.name: m.value for m in runtime}
        return
    members = stub_members(CLASSES[name])
    public = {n for n in vars(runtime) if not n.startswith("_")}
    assert {n for n in members if not n.startswith("_")} == public
    for member, node in members.items():
        attribute = inspect.getattr_static(runtime, member)
        if isinstance(attribute, property):
            continue
        if member == "__init__" or not member.startswith("__"):
            assert stub_parameters(node) == runtime_parameters(getattr(runtime, member)), member
