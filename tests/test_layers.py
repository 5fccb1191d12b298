"""The layers of the package, read from its import statements.

Top to bottom: cli -> plots, data -> analyses -> public layer -> core. Nothing lower imports
anything higher, and no function hides an import of the package's own modules (that is how
import cycles were hidden before).
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "slipgait"

#: Rank of each layer; a module may import only modules of its own rank or lower.
RANKS = {"core": 0, "public": 1, "analyses": 2, "data": 3, "plots": 3, "cli": 4}
PUBLIC_MODULES = {"__init__", "chains", "params", "maps", "memory", "mesh", "motion", "vocabulary"}


def _layer(module: str) -> str:
    """Layer of a dotted module name inside ``slipgait``."""
    parts = module.split(".")
    assert parts[0] == "slipgait"
    if len(parts) == 1 or parts[1] in PUBLIC_MODULES:
        return "public"
    if parts[1] == "__main__":  # ``python -m slipgait`` is the command line
        return "cli"
    return parts[1]


def _module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1] + ["__init__"] if len(parts) == 2 else parts[:-1]
    return ".".join(parts)


def _imports(tree: ast.AST, module: str, is_package: bool):
    """(imported module, line, inside a function) of every import of a slipgait module."""
    base = module.split(".") if is_package else module.split(".")[:-1]
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                target = ".".join(
                    base[: len(base) - node.level + 1] + ([node.module] if node.module else [])
                )
            else:
                target = node.module or ""
            names = [target]
        elif isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        else:
            continue
        for name in names:
            if name == "slipgait" or name.startswith("slipgait."):
                yield name, node


def _function_nodes(tree: ast.AST) -> set[int]:
    inside = set()
    for fn in ast.walk(tree):
        if isinstance(fn, ast.FunctionDef | ast.AsyncFunctionDef):
            for node in ast.walk(fn):
                if isinstance(node, ast.Import | ast.ImportFrom):
                    inside.add(id(node))
    return inside


MODULES = sorted(p for p in PACKAGE.rglob("*.py") if "__pycache__" not in p.parts)
CORE_MODULES = [p for p in MODULES if _layer(_module_name(p)) == "core"]


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_module_imports_a_higher_layer_or_hides_an_import(path):
    tree = ast.parse(path.read_text(), filename=str(path))
    module = _module_name(path)
    here = RANKS[_layer(module)]
    in_function = _function_nodes(tree)
    for target, node in _imports(tree, module, path.name == "__init__.py"):
        there = _layer(target)
        assert RANKS[there] <= here, (
            f"{path.relative_to(PACKAGE)}:{node.lineno} ({_layer(module)}) "
            f"imports {target} ({there})"
        )
        assert id(node) not in in_function, (
            f"{path.relative_to(PACKAGE)}:{node.lineno} imports {target} inside a function"
        )
        if _layer(module) == "core":
            assert there == "core", f"core module {module} imports {target}"


@pytest.mark.parametrize("path", CORE_MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_core_imports_no_third_party_layers(path):
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.Import | ast.ImportFrom):
            names = (
                [a.name for a in node.names]
                if isinstance(node, ast.Import)
                else [node.module or ""]
            )
            for name in names:
                top = name.split(".")[0]
                assert top not in {"xarray", "matplotlib", "snakemake", "scipy", "netCDF4"}, (
                    f"{path.name}:{node.lineno} imports {name}"
                )


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_modules_and_functions_stay_small(path):
    text = path.read_text()
    assert text.count("\n") <= 650, f"{path.relative_to(PACKAGE)} has {text.count(chr(10))} lines"
    tree = ast.parse(text)
    for fn in ast.walk(tree):
        if isinstance(fn, ast.FunctionDef | ast.AsyncFunctionDef):
            body = fn.body[1:] if ast.get_docstring(fn) else fn.body
            if not body:
                continue
            n = body[-1].end_lineno - body[0].lineno + 1
            assert n <= 90, (
                f"{path.relative_to(PACKAGE)}:{fn.lineno} {fn.name} has {n} lines of code"
            )
