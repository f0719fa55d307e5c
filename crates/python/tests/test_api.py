"""The public API: docstrings on every public name, stubs that list what the module has."""

import ast
import doctest
import inspect
import pathlib

import shapemorph as sm

STUB = pathlib.Path(sm.__file__).with_name("_shapemorph.pyi")


def public(obj):
    return sorted(n for n in dir(obj) if not n.startswith("_"))


def stub_names():
    tree = ast.parse(STUB.read_text())
    top, members = set(), {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            top.add(node.name)
            members[node.name] = {
                n.name if isinstance(n, ast.FunctionDef) else n.target.id
                for n in node.body
                if isinstance(n, ast.FunctionDef) or (isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name))
            }
        elif isinstance(node, ast.FunctionDef):
            top.add(node.name)
    return top, members


def test_every_public_name_has_a_docstring():
    assert sm.__doc__
    for name in sm.__all__:
        obj = getattr(sm, name)
        assert inspect.getdoc(obj), name
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            for member in public(obj):
                assert inspect.getdoc(getattr(obj, member)), f"{name}.{member}"


def test_stubs_list_the_module():
    assert (STUB.parent / "py.typed").exists()
    top, members = stub_names()
    assert set(sm.__all__) <= top
    for name in sm.__all__:
        obj = getattr(sm, name)
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            assert set(public(obj)) == {m for m in members[name] if not m.startswith("_")}, name


def test_package_doctest():
    failures, tried = doctest.testmod(sm)
    assert tried > 0 and failures == 0
