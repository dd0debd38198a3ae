"""The .pyi stubs are true to the native modules: the same public names at module level and, for
every class, the same public members (methods, properties, attributes)."""
import ast
import inspect
import pathlib

import pytest

import inshape
from inshape import _identify, _inshape

PACKAGE = pathlib.Path(inshape.__file__).parent


def stub_names(path):
    tree = ast.parse(path.read_text())
    top, classes = set(), {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            top.add(node.name)
        if isinstance(node, ast.ClassDef):
            members = set()
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    members.add(item.name)
                elif isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name):
                    members.add(item.target.id)
            classes[node.name] = {m for m in members if not m.startswith("_")}
    return {n for n in top if not n.startswith("_")}, classes


def module_names(module):
    top = {n for n, v in vars(module).items() if not n.startswith("_") and (inspect.isclass(v) or inspect.isroutine(v))}
    classes = {}
    for n in top:
        v = getattr(module, n)
        if inspect.isclass(v) and not issubclass(v, BaseException):
            classes[n] = {m for m in vars(v) if not m.startswith("_")}
    return top, classes


@pytest.mark.parametrize("module,stub", [(_inshape, "_inshape.pyi"), (_identify, "_identify.pyi")])
def test_stub_matches_module(module, stub):
    s_top, s_classes = stub_names(PACKAGE / stub)
    m_top, m_classes = module_names(module)
    assert s_top - m_top == set(), "in the stub, not in the module"
    assert m_top - s_top == set(), "in the module, not in the stub"
    for name, members in m_classes.items():
        assert s_classes.get(name, set()) == members, name


def test_stub_check_can_fail(tmp_path):
    broken = tmp_path / "broken.pyi"
    broken.write_text((PACKAGE / "_inshape.pyi").read_text().replace("def report(", "def report_renamed("))
    s_top, _ = stub_names(broken)
    m_top, _ = module_names(_inshape)
    assert "report" in m_top - s_top


def test_stub_signatures_name_the_real_arguments():
    # pybind11 puts the real signature first in each docstring: the stub's argument names must match.
    tree = ast.parse((PACKAGE / "_inshape.pyi").read_text())
    for node in tree.body:
        if isinstance(node, ast.FunctionDef) and not node.name.startswith("_"):
            doc = getattr(_inshape, node.name).__doc__ or ""
            for arg in node.args.args:
                assert f"{arg.arg}:" in doc, f"{node.name}({arg.arg})"
