"""Sphinx extension: the ``api-modules`` directive, one autodoc section per module of a package.

The API page must follow the code without being edited when a module is added, renamed or
split. ``.. api-modules:: slipgait.analyses`` walks the package (sub-packages included, names
starting with ``_`` left out), and for the package and each of its modules writes a section
titled with the module's name that holds ``.. automodule:: NAME`` with ``:members:``: the
module docstring, then every public class, function and documented constant (``__all__``
when the module has one).

An object that the page documented before (a class of :mod:`slipgait.params` that the page
showed as ``slipgait.Params``) is left out of later modules, so each object is described
once and a short cross-reference such as ``Params`` has a single target. A module that fails
to import is an autodoc warning, which fails the book's build (warnings are errors).

Options: ``:no-submodules:`` documents only the named modules; ``:exclude: a.b, c`` leaves
out modules (and their sub-modules).
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
from types import ModuleType
from typing import Any

from docutils import nodes
from docutils.parsers.rst import directives
from docutils.statemachine import StringList
from sphinx.application import Sphinx
from sphinx.util.docutils import SphinxDirective
from sphinx.util.nodes import nested_parse_with_titles

_ENV_KEY = "api_reference_documented"


def module_names(package: str, exclude: tuple[str, ...] = ()) -> list[str]:
    """The package and its public modules, depth first in name order.

    Parameters
    ----------
    package : str
        Importable name of a package or a plain module.
    exclude : tuple of str
        Module names left out, with everything below them.

    Returns
    -------
    list of str
        ``package`` first; a plain module gives just itself.
    """
    root = importlib.import_module(package)
    names = [package]
    if hasattr(root, "__path__"):
        found = pkgutil.walk_packages(root.__path__, prefix=f"{package}.")
        names += sorted(info.name for info in found)

    def keep(name: str) -> bool:
        private = any(part.startswith("_") for part in name.split("."))
        excluded = any(name == x or name.startswith(f"{x}.") for x in exclude)
        return not private and not excluded

    return [name for name in names if keep(name)]


def documented_members(module: ModuleType) -> dict[str, Any]:
    """The members autodoc's ``:members:`` shows for a module: ``__all__``, or what it defines.

    Parameters
    ----------
    module : module
        An imported module.

    Returns
    -------
    dict
        Name -> object, for the classes and functions only (constants are not identities).
    """
    names = getattr(module, "__all__", None)
    if names is None:
        names = [
            n
            for n, v in vars(module).items()
            if not n.startswith("_") and getattr(v, "__module__", None) == module.__name__
        ]
    out = {}
    for name in names:
        obj = getattr(module, name, None)
        if inspect.isclass(obj) or inspect.isroutine(obj):
            out[name] = obj
    return out


class ApiModules(SphinxDirective):
    """``.. api-modules:: PACKAGE [PACKAGE ...]``: a section of autodoc per module."""

    required_arguments = 1
    optional_arguments = 20
    has_content = False
    option_spec = {  # noqa: RUF012 - docutils' interface
        "no-submodules": directives.flag,
        "exclude": directives.unchanged,
    }

    def run(self) -> list[nodes.Node]:
        """Parse one ``automodule`` per module into its own section."""
        exclude = tuple(x.strip() for x in self.options.get("exclude", "").split(",") if x.strip())
        # Objects documented so far on this page (by identity): each is described once.
        seen: set[int] = self.env.temp_data.setdefault(_ENV_KEY, {}).setdefault(
            self.env.docname, set()
        )
        names: list[str] = []
        for package in self.arguments:
            if "no-submodules" in self.options:
                names.append(package)
            else:
                names.extend(n for n in module_names(package, exclude) if n not in names)
        out: list[nodes.Node] = []
        for name in names:
            out.append(self._section(name, seen))
        return out

    def _section(self, name: str, seen: set[int]) -> nodes.section:
        module = importlib.import_module(name)
        members = documented_members(module)
        # A package's name for a function of its sub-module of the same name (``cli.main``) is
        # the sub-module's name too: that function is described in the sub-module's section.
        submodules = {info.name for info in pkgutil.iter_modules(getattr(module, "__path__", []))}
        shadowing = set(members) & submodules
        members = {n: obj for n, obj in members.items() if n not in shadowing}
        again = sorted({n for n, obj in members.items() if id(obj) in seen} | shadowing)
        seen.update(id(obj) for obj in members.values())
        lines = [f".. automodule:: {name}", "   :members:"]
        if again:
            lines.append(f"   :exclude-members: {', '.join(again)}")
        section = nodes.section(ids=[nodes.make_id(f"api-{name}")])
        section += nodes.title("", "", nodes.literal(name, name))
        source = self.get_source_info()[0]
        content = StringList(lines, source=source)
        nested_parse_with_titles(self.state, content, section)
        return section


def setup(app: Sphinx) -> dict[str, Any]:
    """Register the ``api-modules`` directive."""
    app.add_directive("api-modules", ApiModules)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
