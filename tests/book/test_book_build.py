"""The Jupyter Book builds offline with warnings as errors, from the pages that exist.

Static checks of the built HTML (no remote script, style sheet, font or image; MathJax
served by the book; every relative link resolves) and of the build helper in
``book/build.py`` (TOC order and filtering, unlisted notebooks, failure on a cell error or a
Sphinx warning). The browser checks are in ``test_book_browser.py``.
"""

from __future__ import annotations

import importlib.util
import json
import os
import re
import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path
from types import ModuleType
from urllib.parse import unquote, urlsplit

import pytest
import yaml

REPO_ROOT = Path(__file__).resolve().parents[2]
BOOK_DIR = REPO_ROOT / "book"

CHAPTERS = [
    "intro",
    "notebooks/model",
    "notebooks/finite_stability",
    "notebooks/viability",
    "notebooks/one_step",
    "notebooks/transitions",
    "notebooks/claims",
    "notebooks/claims_variants",
    "notebooks/transition_example",
    "notebooks/fixed_points",
    "notebooks/planner",
    "notebooks/energy_study",
    "notebooks/atlas",
    "notebooks/performance",
    "api",
    "cli",
    "reproduce",
]
MY_PAGES = ["intro", "notebooks/model", "notebooks/performance", "api", "cli", "reproduce"]
REMOTE = re.compile(r"^(?:[a-z][a-z0-9+.-]*:)?//", re.IGNORECASE)
CSS_URL = re.compile(r"""(?:url\(\s*['"]?|@import\s+['"])([^'")\s]+)""", re.IGNORECASE)
#: index.html, which only redirects to the root page.
REFRESH_ONLY = re.compile(r'<meta http-equiv="refresh"', re.IGNORECASE)


class _Refs(HTMLParser):
    """Collect the resources and links of one HTML page."""

    RESOURCE_ATTRS = {
        "script": "src",
        "img": "src",
        "iframe": "src",
        "source": "src",
        "video": "src",
        "audio": "src",
        "embed": "src",
        "object": "data",
    }

    def __init__(self) -> None:
        super().__init__()
        self.resources: list[str] = []  # loaded by the browser on page load
        self.links: list[str] = []  # <a href>
        self.inline_scripts: list[str] = []
        self.styles: list[str] = []  # <style> bodies and style="" attributes
        self.has_math = False
        self._in: str | None = None

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = {k: v or "" for k, v in attrs}
        if "math" in a.get("class", "").split():
            self.has_math = True
        if a.get("style"):
            self.styles.append(a["style"])
        if tag == "link" and a.get("href"):
            self.resources.append(a["href"])
        elif tag == "a" and a.get("href"):
            self.links.append(a["href"])
        elif tag in self.RESOURCE_ATTRS and a.get(self.RESOURCE_ATTRS[tag]):
            self.resources.append(a[self.RESOURCE_ATTRS[tag]])
        if tag in ("script", "style") and not a.get("src"):
            self._in = tag

    def handle_endtag(self, tag: str) -> None:
        if tag == self._in:
            self._in = None

    def handle_data(self, data: str) -> None:
        if self._in == "script":
            self.inline_scripts.append(data)
        elif self._in == "style":
            self.styles.append(data)


def _parse(page: Path) -> _Refs:
    refs = _Refs()
    refs.feed(page.read_text(encoding="utf-8"))
    return refs


def _local_target(page: Path, ref: str) -> Path | None:
    """File a relative reference of ``page`` points to; None for fragments and data URLs."""
    parts = urlsplit(ref)
    if parts.scheme in ("data", "mailto", "javascript") or not parts.path:
        return None
    return (page.parent / unquote(parts.path)).resolve()


# --------------------------------------------------------------------------- build helper


def test_toc_lists_the_chapters_in_reading_order(book_build: ModuleType) -> None:
    assert book_build.toc_files(book_build.load_toc()) == CHAPTERS


def test_every_chapter_of_the_toc_exists_in_the_repository(book_build: ModuleType) -> None:
    # the build leaves out a missing page instead of failing, so check here that none is
    missing = []
    for name in book_build.toc_files(book_build.load_toc()):
        folder, page = (
            (REPO_ROOT / "notebooks", name.split("/", 1)[1])
            if name.startswith("notebooks/")
            else (book_build.BOOK_DIR, name)
        )
        if not any((folder / f"{page}{suffix}").is_file() for suffix in (".md", ".ipynb")):
            missing.append(name)
    assert missing == []


def test_every_notebook_has_a_place_in_the_toc(book_build: ModuleType) -> None:
    assert book_build.unlisted_notebooks(book_build.load_toc()) == []


def test_unlisted_notebook_is_named(book_build: ModuleType, tmp_path: Path) -> None:
    (tmp_path / "model.md").write_text("# model\n")
    (tmp_path / "extra_study.md").write_text("# extra\n")
    assert book_build.unlisted_notebooks(book_build.load_toc(), tmp_path) == ["extra_study.md"]
    with pytest.raises(book_build.BookBuildError, match=r"notebooks/extra_study\.md"):
        book_build.stage_source(tmp_path / "stage", tmp_path, tmp_path)


def test_filter_toc_drops_missing_pages_and_empty_parts(
    book_build: ModuleType, tmp_path: Path
) -> None:
    for name in ("intro", "notebooks/model", "notebooks/claims", "api"):
        (tmp_path / f"{name}.md").parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / f"{name}.md").write_text(f"# {name}\n")
    toc = book_build.filter_toc(book_build.load_toc(), tmp_path)
    assert book_build.toc_files(toc) == ["intro", "notebooks/model", "notebooks/claims", "api"]
    assert [p["caption"] for p in toc["parts"]] == ["The model", "Findings", "Software"]
    (tmp_path / "notebooks" / "claims.md").unlink()
    toc = book_build.filter_toc(book_build.load_toc(), tmp_path)
    assert [p["caption"] for p in toc["parts"]] == ["The model", "Software"]
    (tmp_path / "intro.md").unlink()
    with pytest.raises(book_build.BookBuildError, match="root page"):
        book_build.filter_toc(book_build.load_toc(), tmp_path)


def test_missing_results_folder_is_a_value_error(book_build: ModuleType, tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="does_not_exist"):
        book_build.build_book(tmp_path / "does_not_exist", tmp_path / "out")


def test_mathjax_is_pinned_to_version_3_by_npm_lock() -> None:
    package = json.loads((BOOK_DIR / "package.json").read_text())
    lock = json.loads((BOOK_DIR / "package-lock.json").read_text())
    wanted = package["dependencies"]["mathjax"]
    locked = lock["packages"]["node_modules/mathjax"]["version"]
    assert locked.split(".")[0] == "3"
    assert lock["packages"][""]["dependencies"]["mathjax"] == wanted
    assert locked == wanted.lstrip("^~=")


def test_docstring_bars_are_escaped_outside_literals() -> None:
    spec = importlib.util.spec_from_file_location(
        "slipgait_book_plain_docstrings", BOOK_DIR / "_ext" / "plain_docstrings.py"
    )
    ext = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ext)
    assert ext.escape_bars("|E_after - E| [J]") == r"\|E_after - E\| [J]"
    assert ext.escape_bars("``|vy| < tol`` and |vy|") == r"``|vy| < tol`` and \|vy\|"
    assert ext.escape_bars(":math:`|x|` or a \\| b") == ":math:`|x|` or a \\| b"


def _api_reference() -> ModuleType:
    spec = importlib.util.spec_from_file_location(
        "slipgait_book_api_reference", BOOK_DIR / "_ext" / "api_reference.py"
    )
    ext = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ext)
    return ext


def test_api_modules_walks_packages_without_private_or_excluded_modules() -> None:
    ext = _api_reference()
    names = ext.module_names("slipgait", exclude=("slipgait.core", "slipgait.analyses"))
    assert names[0] == "slipgait" and "slipgait.params" in names and "slipgait.cli.main" in names
    assert not any(n.startswith(("slipgait.core", "slipgait.analyses")) for n in names)
    assert "slipgait.__main__" not in names
    assert ext.module_names("slipgait.params") == ["slipgait.params"]
    members = ext.documented_members(importlib.import_module("slipgait"))
    assert "Params" in members and "GAITS" not in members  # constants are not identities


NOTEBOOK_HEADER = (REPO_ROOT / "notebooks" / "model.md").read_text(encoding="utf-8")
NOTEBOOK_HEADER = NOTEBOOK_HEADER[: NOTEBOOK_HEADER.index("---", 3) + 3] + "\n\n"


def _code(*cells: str) -> str:
    return "".join(f"```{{code-cell}} ipython3\n{cell}\n```\n\n" for cell in cells)


@pytest.mark.parametrize(
    ("broken", "message"),
    [
        pytest.param(
            _code("x = 1", "raise RuntimeError('boom')"),
            r"^notebook notebooks/model\.md failed in code cell 2 \(.*boom.*\): "
            r"RuntimeError: boom\n(.*\n)*.*RuntimeError: boom",
            id="cell-error",
        ),
        pytest.param(
            "See {doc}`no_such_page`.\n", "jupyter-book build failed", id="sphinx-warning"
        ),
    ],
)
def test_build_fails_on_a_cell_error_or_a_warning(
    book_build: ModuleType, tmp_path: Path, broken: str, message: str
) -> None:
    notebooks = tmp_path / "notebooks"
    notebooks.mkdir()
    text = (REPO_ROOT / "notebooks" / "model.md").read_text(encoding="utf-8")
    header_end = text.index("---", 3) + 3
    (notebooks / "model.md").write_text(
        text[:header_end] + "\n\n# Broken model\n\n" + broken, encoding="utf-8"
    )
    results = tmp_path / "results"
    results.mkdir()
    with pytest.raises(book_build.BookBuildError, match=message):
        book_build.build_book(results, tmp_path / "out", notebooks_dir=notebooks, jobs=2)


# ------------------------------------------------------------- notebooks executed in parallel


def _stage_notebooks(book_build: ModuleType, tmp_path: Path, pages: dict[str, str]) -> Path:
    """Stage the book with ``pages`` (TOC names -> text) as its only notebooks."""
    es5 = tmp_path / "es5"
    es5.mkdir(parents=True)
    (es5 / "tex-mml-chtml.js").write_text("")
    notebooks = tmp_path / "notebooks"
    notebooks.mkdir()
    for name, text in pages.items():
        (notebooks / f"{name}.md").write_text(text, encoding="utf-8")
    stage = book_build.stage_source(tmp_path / "stage", es5, notebooks)
    for page in ("intro", "cli", "reproduce"):  # book/'s own pages read the results
        (stage / f"{page}.md").unlink()
    return stage


def _env(tmp_path: Path) -> dict[str, str]:
    env = dict(os.environ)
    env.update(SLIPGAIT_RESULTS=str(tmp_path), SLIPGAIT_REPO_ROOT=str(REPO_ROOT))
    return env


def _cached_outputs(cache_dir: Path) -> dict[str, list]:
    from jupyter_cache import get_cache

    cache = get_cache(str(cache_dir))
    out = {}
    for record in cache.list_cache_records():
        nb = cache.get_cache_bundle(record.pk).nb
        out[Path(record.uri).name] = [
            (cell.source, cell.outputs) for cell in nb.cells if cell.cell_type == "code"
        ]
    return out


def test_parallel_execution_gives_the_same_outputs_as_one_at_a_time(
    book_build: ModuleType, tmp_path: Path
) -> None:
    pages = {
        "model": (REPO_ROOT / "notebooks" / "model.md").read_text(encoding="utf-8"),
        "claims": NOTEBOOK_HEADER
        + "# Streams\n\n"
        + _code(
            "import os, sys\nprint('to stdout')\nprint('to stderr', file=sys.stderr)",
            "os.getcwd().endswith('notebooks'), os.environ['SLIPGAIT_RESULTS']",
        ),
        "atlas": NOTEBOOK_HEADER + "# Plain text only\n\nNo code cell here.\n",
    }
    outputs = {}
    for jobs in (1, 2):
        stage = _stage_notebooks(book_build, tmp_path / f"jobs{jobs}", pages)
        cache = tmp_path / f"jobs{jobs}" / "cache"
        times = book_build.execute_notebooks(stage, _env(tmp_path), cache, jobs)
        assert sorted(times) == ["notebooks/claims.md", "notebooks/model.md"]  # atlas: no code
        outputs[jobs] = _cached_outputs(cache)
    assert outputs[1] == outputs[2]
    streams = {o.name: o.text for o in outputs[2]["claims.md"][0][1]}
    assert streams == {"stdout": "to stdout\n", "stderr": "to stderr\n"}  # stderr is kept
    result = outputs[2]["claims.md"][1][1][0]["data"]["text/plain"]
    assert result == f"(True, {str(tmp_path)!r})"  # run in its staged folder, with the results
    assert any("image/png" in o.get("data", {}) for _, cell in outputs[2]["model.md"] for o in cell)


def test_notebooks_run_at_the_same_time(book_build: ModuleType, tmp_path: Path) -> None:
    # each notebook waits for the other's file: only two at once can finish
    def meeting(me: str, other: str) -> str:
        return (
            NOTEBOOK_HEADER
            + f"# {me}\n\n"
            + _code(
                "import pathlib, time\n"
                f"pathlib.Path({str(tmp_path / me)!r}).touch()\n"
                "deadline = time.monotonic() + 120\n"
                f"while not pathlib.Path({str(tmp_path / other)!r}).exists():\n"
                "    assert time.monotonic() < deadline, 'the other notebook never started'\n"
                "    time.sleep(0.1)"
            )
        )

    pages = {"claims": meeting("claims", "atlas"), "atlas": meeting("atlas", "claims")}
    stage = _stage_notebooks(book_build, tmp_path, pages)
    times = book_build.execute_notebooks(stage, _env(tmp_path), tmp_path / "cache", jobs=2)
    assert sorted(times) == ["notebooks/atlas.md", "notebooks/claims.md"]


def test_a_failing_notebook_is_named_after_the_others_ran(
    book_build: ModuleType, tmp_path: Path
) -> None:
    pages = {
        "claims": NOTEBOOK_HEADER + "# Fails\n\n" + _code("x = 1", "1 / 0"),
        "atlas": NOTEBOOK_HEADER + "# Runs\n\n" + _code("print('fine')"),
    }
    stage = _stage_notebooks(book_build, tmp_path, pages)
    with pytest.raises(book_build.BookBuildError) as info:
        book_build.execute_notebooks(stage, _env(tmp_path), tmp_path / "cache", jobs=2)
    first, *rest = str(info.value).splitlines()
    assert first == (
        "notebook notebooks/claims.md failed in code cell 2 ('1 / 0'): "
        "ZeroDivisionError: division by zero"
    )
    assert any("ZeroDivisionError" in line for line in rest)  # the traceback follows
    assert list(_cached_outputs(tmp_path / "cache")) == ["atlas.md"]


@pytest.mark.parametrize("jobs", ["0", "-1", "two", "1.5", ""])
def test_bad_jobs_is_refused_in_one_line(
    book_build: ModuleType, tmp_path: Path, jobs: str, capsys: pytest.CaptureFixture
) -> None:
    status = book_build.main(["--results", str(tmp_path), "--out", str(tmp_path), "--jobs", jobs])
    err = capsys.readouterr().err
    assert status == 2
    assert err.count("\n") == 1 and f"--jobs must be a positive integer, got {jobs!r}" in err
    with pytest.raises(ValueError, match="--jobs must be a positive integer"):
        book_build.build_book(tmp_path, tmp_path / "out", jobs=jobs)


# --------------------------------------------------------------------------- built book


def test_every_existing_toc_page_is_built(book_build: ModuleType, book_html: Path) -> None:
    source = book_html.parent / "source"
    staged = yaml.safe_load((source / "_toc.yml").read_text()) if source.is_dir() else None
    expected = [
        name
        for name in CHAPTERS
        if (REPO_ROOT / f"{name}.md").is_file() or (BOOK_DIR / f"{name}.md").is_file()
    ]
    for name in MY_PAGES:
        assert name in expected, f"{name}.md is missing from the repository"
    if staged is not None:
        assert book_build.toc_files(staged) == expected
    for name in expected:
        assert (book_html / f"{name}.html").is_file(), f"{name}.html was not built"
    assert (book_html / "index.html").is_file()


def test_every_notebook_came_from_the_parallel_execution(
    book_build: ModuleType, book_html: Path
) -> None:
    # myst-nb found every page's outputs in the cache that build.py filled; none it ran again
    cache = book_html.parent / ".jupyter_cache"
    if not cache.is_dir():
        pytest.skip(f"{book_html} was not built by build.py here (no {cache})")
    assert book_build.unexecuted_pages(cache) == []
    notebooks = [
        name
        for name in CHAPTERS
        if book_build._myst_notebook(book_html.parent / "source" / f"{name}.md") is not None
    ]
    assert len(notebooks) > 10 and sorted(_cached_outputs(cache)) == sorted(
        f"{Path(name).name}.md" for name in notebooks
    )


def test_no_remote_resources_in_pages(built_pages: list[Path]) -> None:
    problems = []
    for page in built_pages:
        refs = _parse(page)
        for ref in refs.resources:
            if REMOTE.match(ref):
                problems.append(f"{page.name}: loads {ref}")
        for body in refs.inline_scripts:
            problems += [
                f"{page.name}: inline script names {u}" for u in re.findall(r"https?://\S+", body)
            ]
        for style in refs.styles:
            problems += [
                f"{page.name}: style loads {u}" for u in CSS_URL.findall(style) if REMOTE.match(u)
            ]
    assert not problems, "\n".join(problems)


def test_no_remote_urls_in_style_sheets(book_html: Path) -> None:
    sheets = sorted(book_html.rglob("*.css"))
    assert sheets
    problems = [
        f"{css.relative_to(book_html)}: {url}"
        for css in sheets
        for url in CSS_URL.findall(css.read_text(encoding="utf-8", errors="replace"))
        if REMOTE.match(url)
    ]
    assert not problems, "\n".join(problems)


def test_every_page_links_the_book_style_sheet(book_html: Path, built_pages: list[Path]) -> None:
    # book/_static/slipgait.css keeps wide tables inside the article column (Jupyter Book
    # links every .css of book/_static); the browser test checks what it does
    sheet = book_html / "_static" / "slipgait.css"
    assert sheet.is_file(), f"{sheet} was not copied into the book"
    assert sheet.read_text(encoding="utf-8") == (BOOK_DIR / "_static" / "slipgait.css").read_text(
        encoding="utf-8"
    )
    unlinked = [
        page.relative_to(book_html).as_posix()
        for page in built_pages
        if not any(
            _local_target(page, ref) == sheet.resolve()
            for ref in _parse(page).resources
            if ref.split("?")[0].endswith("slipgait.css")
        )
        and not REFRESH_ONLY.search(page.read_text(encoding="utf-8"))
    ]
    assert not unlinked, f"pages without the book's style sheet: {unlinked}"


def test_relative_references_resolve(built_pages: list[Path]) -> None:
    missing = []
    for page in built_pages:
        refs = _parse(page)
        for ref in refs.resources + refs.links:
            if REMOTE.match(ref) or urlsplit(ref).scheme:
                continue
            target = _local_target(page, ref)
            if target is not None and not target.exists():
                missing.append(f"{page.name}: {ref}")
    assert not missing, "\n".join(missing)


def test_mathjax_is_served_by_the_book(book_html: Path, built_pages: list[Path]) -> None:
    with_math = [p for p in built_pages if _parse(p).has_math]
    assert book_html / "notebooks" / "model.html" in with_math
    for page in with_math:
        scripts = [r for r in _parse(page).resources if "mathjax" in r]
        assert len(scripts) == 1, f"{page.name}: MathJax scripts {scripts}"
        target = _local_target(page, scripts[0])
        assert target == (book_html / "_static" / "mathjax" / "tex-mml-chtml.js").resolve()
        assert target.is_file()
    fonts = book_html / "_static" / "mathjax" / "output" / "chtml" / "fonts" / "woff-v2"
    assert len(list(fonts.glob("*.woff"))) > 10
    # Self-contained: copies, not links into book/_vendor.
    links = [p for p in (book_html / "_static").rglob("*") if p.is_symlink()]
    assert not links, f"symbolic links in the HTML: {links[:5]}"


def test_my_pages_have_their_content(book_html: Path) -> None:
    model = (book_html / "notebooks" / "model.html").read_text(encoding="utf-8")
    # the disk's radius and frequency, typeset by MathJax from a cell's Markdown output
    assert r"\(L = 0.086" in model and r"\omega = 13.69" in model
    assert "liftoff_before_touchdown" in model  # the table of outcome codes
    assert "r_0\\sin\\alpha" in model and "Decision" in model
    assert "<img" in model
    api = (book_html / "api.html").read_text(encoding="utf-8")
    for name in ("Params", "Tolerances", "step", "sweep", "iterate", "trajectory", "StepResult"):
        assert f'id="slipgait.{name}"' in api, f"api page lacks slipgait.{name}"
    # generated from the code: a section per module of every layer above the kernels
    for package in ("slipgait.analyses", "slipgait.data", "slipgait.plots", "slipgait.cli"):
        for name in _api_reference().module_names(package):
            assert f'id="module-{name}"' in api, f"api page lacks module {name}"
    cli = (book_html / "cli.html").read_text(encoding="utf-8")
    assert "$ slipgait step --help" in cli and "usage: slipgait" in cli
    reproduce = (book_html / "reproduce.html").read_text(encoding="utf-8")
    assert "snakemake -j2" in reproduce and "26,358,400" in reproduce
    performance = (book_html / "notebooks" / "performance.html").read_text(encoding="utf-8")
    if (REPO_ROOT / "benchmarks" / "results.json").is_file():
        assert "Measured results from" in performance
    else:
        assert "python benchmarks/bench_sweep.py" in performance


# --------------------------------------------------------------------------- performance page


def _run_performance_page(monkeypatch: pytest.MonkeyPatch, bench: Path) -> str:
    import jupytext
    from nbclient import NotebookClient

    monkeypatch.setenv("SLIPGAIT_BENCHMARK_RESULTS", str(bench))
    nb = jupytext.read(REPO_ROOT / "notebooks" / "performance.md")
    NotebookClient(nb, timeout=120, kernel_name="python3").execute()
    texts = []
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            texts.append(out.get("text", ""))
            texts.extend(str(v) for v in out.get("data", {}).values())
    return "\n".join(texts)


def test_performance_page_without_results_says_how_to_measure(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    text = _run_performance_page(monkeypatch, tmp_path / "results.json")
    assert "python benchmarks/bench_sweep.py" in text
    assert not re.search(r"\d+\.\d+ h", text)


def test_performance_page_shows_the_recorded_numbers(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    bench = tmp_path / "results.json"
    record = {
        "maps_per_second": {"slipgait": 12345.6, "scipy": 78.9},
        "speedup": 156.5,
        "paper_sweep_seconds": 7200.0,
        "command": "python benchmarks/bench_sweep.py --points 500",
        "machine": "test machine, 2 cores",
        "date": "2026-01-02",
    }
    bench.write_text(json.dumps(record))
    text = _run_performance_page(monkeypatch, bench)
    for expected in (
        "12,345.6",
        "78.90",
        "156.5",
        "7,200 s (2.00 h)",
        "test machine",
        "2026-01-02",
    ):
        assert expected in text


def test_performance_page_rejects_a_malformed_file(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    from nbclient.exceptions import CellExecutionError

    bench = tmp_path / "results.json"
    bench.write_text(json.dumps({"maps_per_second": {"slipgait": 1.0}}))
    with pytest.raises(CellExecutionError, match="speedup"):
        _run_performance_page(monkeypatch, bench)


def test_staged_copy_is_removed_and_rebuilt(book_build: ModuleType, tmp_path: Path) -> None:
    es5 = tmp_path / "es5"
    (es5 / "output").mkdir(parents=True)
    (es5 / "tex-mml-chtml.js").write_text("")
    (es5 / "tex-svg.js").write_text("")
    stage = tmp_path / "stage"
    (stage / "stale.md").parent.mkdir(parents=True)
    (stage / "stale.md").write_text("# stale\n")
    book_build.stage_source(stage, es5, REPO_ROOT / "notebooks")
    assert not (stage / "stale.md").exists()
    assert (stage / "notebooks" / "model.md").is_file()
    assert not (stage / "build.py").exists() and not (stage / "_vendor").exists()
    mathjax = stage / "_mathjax_extra" / "_static" / "mathjax"
    assert sorted(p.name for p in mathjax.iterdir()) == ["output", "tex-mml-chtml.js"]


# ---------------------------------------------------------------- MathJax copy, file by file

FONT = "es5/output/chtml/fonts/woff-v2/MathJax_Main-Regular.woff"


@pytest.fixture
def vendor_copy(book_build: ModuleType, tmp_path: Path) -> Path:
    """A copy of ``book/_vendor`` (installed once with npm ci if needed) to damage."""
    if not (book_build.VENDOR_DIR / "node_modules" / "mathjax").is_dir():
        book_build.ensure_mathjax()
    dst = tmp_path / "_vendor"
    shutil.copytree(book_build.VENDOR_DIR, dst, ignore=shutil.ignore_patterns(".install.lock"))
    return dst


def test_mathjax_manifest_is_for_the_locked_tarball(book_build: ModuleType, tmp_path: Path):
    lines = (BOOK_DIR / "mathjax.sha256").read_text().splitlines()
    lock = json.loads((BOOK_DIR / "package-lock.json").read_text())["packages"]
    entry = lock["node_modules/mathjax"]
    assert lines[0] == f"# mathjax {entry['version']} {entry['integrity']}"
    assert any(line.endswith(f"  {FONT}") for line in lines) and len(lines) > 100
    try:  # regenerated from npm's cache (checked against the lock's sha512): the same
        again = book_build.write_mathjax_manifest(manifest=tmp_path / "m.sha256")
    except book_build.BookBuildError as exc:
        pytest.skip(f"no locked tarball in npm's cache: {exc}")
    assert again.read_text().splitlines() == lines


def test_intact_mathjax_copy_passes(book_build: ModuleType, vendor_copy: Path, monkeypatch):
    monkeypatch.setattr(book_build.shutil, "which", lambda name: None)  # npm is not needed
    es5 = book_build.ensure_mathjax(vendor_copy)
    assert es5 == vendor_copy / "node_modules" / "mathjax" / "es5"
    assert book_build.verify_mathjax(es5.parent) > 100


@pytest.mark.parametrize("damage", ["truncated", "empty", "missing", "changed"])
def test_damaged_mathjax_copy_stops_the_build(
    book_build: ModuleType, vendor_copy: Path, damage: str, monkeypatch
):
    font = vendor_copy / "node_modules" / "mathjax" / FONT
    data = font.read_bytes()
    if damage == "truncated":
        font.write_bytes(data[: len(data) // 2])
    elif damage == "empty":
        font.write_bytes(b"")
    elif damage == "missing":
        font.unlink()
    else:
        font.write_bytes(bytes([data[0] ^ 1]) + data[1:])
    monkeypatch.setattr(book_build.shutil, "which", lambda name: None)  # no reinstall now
    with pytest.raises(book_build.BookBuildError) as info:
        book_build.ensure_mathjax(vendor_copy)
    message = str(info.value)
    assert "\n" not in message and str(font) in message
    assert "Free some space" in message and "node_modules" in message
    # the next build reinstalls: the lock copy that marks an installed copy is gone
    assert not (vendor_copy / "package-lock.json").exists()


def test_mathjax_npm_ci_exit_0_on_a_full_disk_is_caught(
    book_build: ModuleType, vendor_copy: Path, monkeypatch
):
    # npm ci exits 0 despite ENOSPC and leaves zero-byte files (the fonts among them)
    (vendor_copy / "package-lock.json").unlink()
    fonts = (vendor_copy / "node_modules" / "mathjax" / FONT).parent

    def npm_ci_on_full_disk(cmd, cwd, check):
        for font in fonts.iterdir():
            font.write_bytes(b"")
        return subprocess.CompletedProcess(cmd, 0)

    monkeypatch.setattr(book_build.shutil, "which", lambda name: "/usr/bin/npm")
    monkeypatch.setattr(book_build.subprocess, "run", npm_ci_on_full_disk)
    with pytest.raises(book_build.BookBuildError, match=r"has 0 bytes instead of .* more of"):
        book_build.ensure_mathjax(vendor_copy)
    assert not (vendor_copy / "package-lock.json").exists()
