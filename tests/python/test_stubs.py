"""python/mova/_mova.pyi names exactly what the extension module defines, in both directions.

A cheap guard that needs no mypy (scripts/test.sh also runs mypy.stubtest when mypy is
installed). Names are compared at module level and, for each class, its public members.
"""

import ast
import inspect
from pathlib import Path

import mova._mova as ext

# The stub shipped beside the module (the installed package, or the build tree's copy), else
# the source tree's.
_SHIPPED = Path(ext.__file__).resolve().parent / "_mova.pyi"
_SOURCE = Path(__file__).resolve().parents[2] / "python" / "mova" / "_mova.pyi"
STUB = _SHIPPED if _SHIPPED.is_file() else _SOURCE


def _public(name):
    return not name.startswith("_") or name == "__version__"


def _stub_tree():
    return ast.parse(STUB.read_text(encoding="utf-8"))


def _stub_names(body):
    names = set()
    for node in body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
        elif isinstance(node, ast.Assign):
            names.update(t.id for t in node.targets if isinstance(t, ast.Name))
    return {n for n in names if _public(n)}


def _stub_classes():
    return {n.name: n for n in _stub_tree().body if isinstance(n, ast.ClassDef)}


def _runtime_names():
    return {n for n in dir(ext) if _public(n) and not inspect.ismodule(getattr(ext, n))}


def _runtime_members(cls):
    # Members the class defines itself (pybind11 puts them in the class __dict__), plus nested
    # classes such as OrientationEkf.State.
    return {n for n in vars(cls) if not n.startswith("_")}


def test_every_module_name_has_a_stub():
    missing = _runtime_names() - _stub_names(_stub_tree().body)
    assert not missing, f"mova._mova defines names that {STUB.name} lacks: {sorted(missing)}"


def test_every_stub_name_exists_in_the_module():
    extra = sorted(_stub_names(_stub_tree().body) - _runtime_names())
    assert not extra, f"{STUB.name} declares names mova._mova does not have: {extra}"


def test_class_members_match():
    problems = []
    for name, node in sorted(_stub_classes().items()):
        if not _public(name) or not hasattr(ext, name):
            continue
        runtime = _runtime_members(getattr(ext, name))
        stub = _stub_names(node.body)
        if runtime - stub:
            problems.append(f"{name}: no stub for {sorted(runtime - stub)}")
        if stub - runtime:
            problems.append(f"{name}: stubbed but absent at run time: {sorted(stub - runtime)}")
    assert not problems, "; ".join(problems)


def test_stub_is_complete_python_with_docstrings_for_functions():
    tree = _stub_tree()
    undocumented = [
        n.name
        for n in tree.body
        if isinstance(n, ast.FunctionDef) and _public(n.name) and ast.get_docstring(n) is None
    ]
    # Every module-level function says what it does and in which units; overloads count once.
    assert not undocumented, f"functions without a docstring in {STUB.name}: {undocumented}"
