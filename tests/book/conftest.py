"""Fixtures of the book tests: the build helper and one built book per test session.

The book is built once per session with :func:`build_book` from ``book/build.py`` (warnings
as errors, notebooks executed), unless ``SLIPGAIT_BOOK_HTML`` names the HTML folder of a book
that is already built. The results folder the notebooks read is, in order of preference:
``$SLIPGAIT_RESULTS``; the session fixture ``tiny_results`` if a conftest visible here
defines it (the workflow tests' end-to-end run of config/test.yaml); an empty folder if no
notebook reads datasets. Otherwise the tests fail and say so.
"""

from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path
from types import ModuleType

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
BOOK_DIR = REPO_ROOT / "book"
#: Notebooks that do not read the workflow's datasets.
DATA_FREE = frozenset({"model.md", "performance.md"})


def _load_module(name: str, path: Path) -> ModuleType:
    # Loaded under a unique name: "build" would clash with the PyPA build package.
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None, f"cannot load {path}"
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="session")
def book_build() -> ModuleType:
    """The module ``book/build.py``."""
    return _load_module("slipgait_book_build", BOOK_DIR / "build.py")


@pytest.fixture(scope="session")
def book_results_dir(request: pytest.FixtureRequest, tmp_path_factory) -> Path:
    """Folder of datasets the notebooks read while the book is built."""
    if os.environ.get("SLIPGAIT_RESULTS"):
        path = Path(os.environ["SLIPGAIT_RESULTS"])
        assert path.is_dir(), f"SLIPGAIT_RESULTS={path} is not a folder"
        return path
    try:
        return Path(request.getfixturevalue("tiny_results"))
    except pytest.FixtureLookupError:
        pass
    readers = sorted(
        p.name for p in (REPO_ROOT / "notebooks").glob("*.md") if p.name not in DATA_FREE
    )
    if readers:
        pytest.fail(
            f"notebooks {', '.join(readers)} read the workflow's datasets, but the book tests "
            "got none: set SLIPGAIT_RESULTS, or make the session fixture `tiny_results` "
            "(tests/conftest.py) available"
        )
    return tmp_path_factory.mktemp("empty_results")


@pytest.fixture(scope="session")
def book_html(book_build: ModuleType, request: pytest.FixtureRequest, tmp_path_factory) -> Path:
    """HTML folder of the built book (it holds ``index.html``).

    In order of preference: ``$SLIPGAIT_BOOK_HTML``; the book that the workflow's last rule
    built in the tiny end-to-end run (``tiny_workdir/book/_build/html``: built with warnings
    as errors on config/test.yaml); a fresh build on ``book_results_dir``.
    """
    given = os.environ.get("SLIPGAIT_BOOK_HTML")
    if given:
        html = Path(given)
        assert (html / "index.html").is_file(), f"SLIPGAIT_BOOK_HTML={html} has no index.html"
        return html
    try:
        workdir = Path(request.getfixturevalue("tiny_workdir"))
    except pytest.FixtureLookupError:
        workdir = None
    if workdir is not None:
        html = workdir / "book" / "_build" / "html"
        if (html / "index.html").is_file():
            return html
        _, proc = request.getfixturevalue("tiny_run")
        pytest.fail("the tiny workflow run did not build the book:\n" + proc.stderr[-6000:])
    results = request.getfixturevalue("book_results_dir")  # only needed to build
    return book_build.build_book(results, tmp_path_factory.mktemp("book"))


@pytest.fixture(scope="session")
def built_pages(book_html: Path) -> list[Path]:
    """Every HTML page of the book (theme templates under ``_static`` excluded)."""
    pages = sorted(
        p
        for p in book_html.rglob("*.html")
        if p.relative_to(book_html).parts[0] not in {"_static", "_sources", "_images", "reports"}
    )
    assert pages, f"no HTML pages in {book_html}"
    return pages
