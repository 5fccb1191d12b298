"""Build the slipgait Jupyter Book, offline, with warnings as errors.

The book's sources are spread over two folders: the pages of ``book/`` (configuration,
introduction, API, CLI and reproduction pages) and the MyST markdown notebooks of the
repository's ``notebooks/`` folder. Jupyter Book 1 only builds files inside its source
folder, so this script stages one source tree and builds it:

1. ``npm ci`` installs MathJax 3 (``book/package.json``, ``book/package-lock.json``) into
   ``book/_vendor/node_modules``; skipped when it is already installed from the same lock.
   Either way the copy is then verified file by file against ``book/mathjax.sha256`` (size
   and SHA-256 of every file of the locked tarball): ``npm ci`` exits 0 on a full disk and
   leaves empty files, so a missing, empty or changed file stops the build with its name.
2. ``<out>/_build/source`` receives a copy of ``book/`` and of ``notebooks/*.md`` (as
   ``notebooks/<name>.md``), a ``_toc.yml`` that keeps only the pages of ``book/_toc.yml``
   whose file exists, and ``_mathjax_extra/_static/mathjax/`` linking to MathJax's files.
3. Every staged page that is a MyST notebook with code cells is executed, ``--jobs N`` at a
   time (each in its own kernel; the longest of the previous build first), with
   ``SLIPGAIT_RESULTS`` (the results folder) and ``SLIPGAIT_REPO_ROOT`` (the repository) in
   its environment, in its staged folder, with the timeout and ``allow_errors`` of
   ``execute`` in ``_config.yml``. The executed notebooks go into a new jupyter-cache,
   ``<out>/_build/.jupyter_cache``, and the staged ``_config.yml`` says
   ``execute_notebooks: cache``: myst-nb takes every page's outputs from there instead of
   executing the notebooks again one after another, and the pages stay the ``.md`` files
   (same HTML as when myst-nb executes them). A cell that raises stops the build here with
   the notebook, the cell and the error on one line, then the traceback.
4. ``jupyter-book build --warningiserror --keep-going --all`` builds it into
   ``<out>/_build/html``.

Usage::

    python book/build.py --results results        # HTML in book/_build/html
    python book/build.py --results results --jobs 1  # one notebook at a time
    SLIPGAIT_RESULTS=results python book/build.py
    python book/build.py --write-mathjax-manifest # after changing MathJax's version

``--write-mathjax-manifest`` rewrites ``book/mathjax.sha256`` from the tarball that the lock's
``integrity`` (SHA-512) names, read from npm's cache (``npm cache add mathjax@VERSION`` puts it
there) and checked against that SHA-512 first, so the manifest never comes from a damaged install.

``--jobs`` defaults to the number of CPUs this process may use; the HTML does not depend on
it. The exit status is non-zero when any step fails, including any Sphinx warning or a
notebook cell that raises (2 for a ``--jobs`` that is not a positive integer).

Adding a chapter: write ``notebooks/<name>.md`` as a MyST markdown notebook (jupytext header
with ``format_name: myst`` and the ``python3`` kernelspec, cells in ``{code-cell} ipython3``
fences) that reads its data from ``os.environ["SLIPGAIT_RESULTS"]``, and list it as
``- file: notebooks/<name>`` in ``book/_toc.yml`` (the eleven planned chapters are listed
already). A notebook missing from the TOC stops the build with a message naming it.
"""

from __future__ import annotations

import argparse
import asyncio
import base64
import copy
import fcntl
import filecmp
import hashlib
import io
import json
import os
import re
import shutil
import subprocess
import sys
import tarfile
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path
from typing import Any

import jupytext
import yaml
from jupyter_cache import get_cache
from jupyter_cache.base import CacheBundleIn
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError

BOOK_DIR = Path(__file__).resolve().parent
REPO_ROOT = BOOK_DIR.parent
NOTEBOOKS_DIR = REPO_ROOT / "notebooks"
VENDOR_DIR = BOOK_DIR / "_vendor"
#: Size and SHA-256 of every file of the locked MathJax tarball (``--write-mathjax-manifest``).
MATHJAX_MANIFEST = BOOK_DIR / "mathjax.sha256"

#: Folder of the staged source that ``html_extra_path`` in ``_config.yml`` names.
MATHJAX_EXTRA = "_mathjax_extra"
#: MathJax component that ``mathjax_path`` in ``_config.yml`` names.
MATHJAX_ENTRY = "tex-mml-chtml.js"
#: Top-level entries of MathJax's ``es5/`` folder that pages never load (other combined
#: components and the node entry point); everything else is served with the book.
MATHJAX_UNUSED = frozenset(
    {
        "latest.js",
        "mml-chtml.js",
        "mml-svg.js",
        "node-main.js",
        "tex-chtml.js",
        "tex-chtml-full.js",
        "tex-chtml-full-speech.js",
        "tex-mml-svg.js",
        "tex-svg.js",
        "tex-svg-full.js",
    }
)
#: Entries of ``book/`` that are not book pages and are not staged.
NOT_STAGED = frozenset(
    {
        "_build",
        "_vendor",
        "notebooks",
        "build.py",
        "package.json",
        "package-lock.json",
        "mathjax.sha256",
        ".gitignore",
        "__pycache__",
        ".ipynb_checkpoints",
    }
)
PAGE_SUFFIXES = (".md", ".ipynb", ".rst")
_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")


class BookBuildError(RuntimeError):
    """A step of the book build failed; the message says which and why."""


def _locked_mathjax(lock_path: Path = BOOK_DIR / "package-lock.json") -> tuple[str, str]:
    """Version and ``integrity`` (``sha512-<base64>``) of MathJax in the npm lock."""
    entry = json.loads(lock_path.read_text())["packages"]["node_modules/mathjax"]
    return entry["version"], entry["integrity"]


def _manifest_header(version: str, integrity: str) -> str:
    return f"# mathjax {version} {integrity}"


def write_mathjax_manifest(
    npm_cache: Path | None = None, manifest: Path = MATHJAX_MANIFEST
) -> Path:
    """Write ``book/mathjax.sha256`` from the locked MathJax tarball in npm's cache.

    The tarball is found by the lock's ``integrity`` in npm's content-addressed cache and
    checked against it before any line is written; then one line per file of the package:
    ``<sha256>  <size>  <path in the package>``.

    Parameters
    ----------
    npm_cache : Path, optional
        npm's cache folder (default ``$npm_config_cache`` or ``~/.npm``).
    manifest : Path, optional
        The file to write.

    Returns
    -------
    Path
        ``manifest``.

    Raises
    ------
    BookBuildError
        If the tarball is not in the cache or does not match the lock.
    """
    version, integrity = _locked_mathjax()
    algo, _, b64 = integrity.partition("-")
    digest = base64.b64decode(b64)
    hexd = digest.hex()
    cache = npm_cache or Path(os.environ.get("npm_config_cache", Path.home() / ".npm"))
    tarball = cache / "_cacache" / "content-v2" / algo / hexd[:2] / hexd[2:4] / hexd[4:]
    if not tarball.is_file():
        raise BookBuildError(
            f"mathjax {version} is not in npm's cache ({tarball}): run "
            f"`npm cache add mathjax@{version}` first"
        )
    data = tarball.read_bytes()
    if hashlib.new(algo, data).digest() != digest:
        raise BookBuildError(f"{tarball} does not match the lock's integrity {integrity}")
    lines = []
    with tarfile.open(fileobj=io.BytesIO(data), mode="r:gz") as tar:
        for member in tar.getmembers():
            if member.isfile():
                content = tar.extractfile(member).read()
                name = member.name.split("/", 1)[1]  # npm strips the tarball's top folder
                lines.append(f"{hashlib.sha256(content).hexdigest()}  {len(content)}  {name}")
    text = "\n".join([_manifest_header(version, integrity), *sorted(lines, key=_path_of)])
    manifest.write_text(text + "\n")
    return manifest


def _path_of(line: str) -> str:
    return line.split("  ", 2)[2]


def verify_mathjax(package_dir: Path, manifest: Path = MATHJAX_MANIFEST) -> int:
    """Check an installed MathJax file by file against the manifest of its locked tarball.

    Parameters
    ----------
    package_dir : Path
        The installed package (``_vendor/node_modules/mathjax``).
    manifest : Path, optional
        ``book/mathjax.sha256``.

    Returns
    -------
    int
        The number of files checked.

    Raises
    ------
    BookBuildError
        One line naming the first missing, empty or changed file (and how many are bad),
        and how to repair; or naming a manifest that is not for the locked version.
    """
    lines = manifest.read_text().splitlines()
    version, integrity = _locked_mathjax()
    if not lines or lines[0] != _manifest_header(version, integrity):
        raise BookBuildError(
            f"{manifest} is not for the locked mathjax {version}: regenerate it with "
            "`python book/build.py --write-mathjax-manifest`"
        )
    bad = []
    for line in lines[1:]:
        digest, size, name = line.split("  ", 2)
        path = package_dir / name
        if not path.is_file():
            bad.append(f"{path} is missing")
        elif path.stat().st_size != int(size):
            bad.append(f"{path} has {path.stat().st_size} bytes instead of {size}")
        elif hashlib.sha256(path.read_bytes()).hexdigest() != digest:
            bad.append(f"{path} differs from the locked tarball")
    if bad:
        more = f" (and {len(bad) - 1} more of {len(lines) - 1} files)" if len(bad) > 1 else ""
        raise BookBuildError(
            f"MathJax copy is damaged: {bad[0]}{more}; a full disk during `npm ci`? Free some "
            f"space and build again (the next build reinstalls it; or delete "
            f"{package_dir.parent} by hand)"
        )
    return len(lines) - 1


def ensure_mathjax(vendor_dir: Path = VENDOR_DIR, manifest: Path = MATHJAX_MANIFEST) -> Path:
    """Install MathJax with ``npm ci`` unless the locked version is already installed.

    Parameters
    ----------
    vendor_dir : Path
        Folder that receives copies of ``book/package.json`` and ``book/package-lock.json``
        and the ``node_modules`` folder.
    manifest : Path, optional
        Size and SHA-256 of every file of the locked tarball (:func:`verify_mathjax`).

    Returns
    -------
    Path
        MathJax's ``es5`` folder (it contains ``tex-mml-chtml.js``), verified file by file.

    Raises
    ------
    BookBuildError
        If npm is missing, ``npm ci`` fails, or the copy (new or old) has a missing, empty or
        changed file; the copy is then marked for reinstalling by the next build.
    """
    vendor_dir.mkdir(parents=True, exist_ok=True)
    es5 = vendor_dir / "node_modules" / "mathjax" / "es5"
    manifests = ("package.json", "package-lock.json")
    with open(vendor_dir / ".install.lock", "w") as lock:
        # Two builds at once (tests and workflow) must not run npm ci in one folder.
        fcntl.flock(lock, fcntl.LOCK_EX)
        installed = (es5 / MATHJAX_ENTRY).is_file() and all(
            (vendor_dir / name).is_file()
            and filecmp.cmp(BOOK_DIR / name, vendor_dir / name, shallow=False)
            for name in manifests
        )
        if installed:
            _verified(es5, vendor_dir, manifest)
            return es5
        npm = shutil.which("npm")
        if npm is None:
            raise BookBuildError(
                "npm was not found on PATH; it installs MathJax for the offline book "
                "(Debian: apt-get install -y nodejs npm)"
            )
        for name in manifests:
            shutil.copyfile(BOOK_DIR / name, vendor_dir / name)
        cmd = [npm, "ci", "--no-audit", "--no-fund", "--ignore-scripts"]
        done = subprocess.run(cmd, cwd=vendor_dir, check=False)
        if done.returncode != 0:
            (vendor_dir / "package-lock.json").unlink(missing_ok=True)
            raise BookBuildError(f"`npm ci` in {vendor_dir} failed (exit {done.returncode})")
        # npm ci exits 0 on a full disk, leaving empty files: its exit status is not enough
        _verified(es5, vendor_dir, manifest)
    return es5


def _verified(es5: Path, vendor_dir: Path, manifest: Path) -> None:
    """:func:`verify_mathjax`; on a damaged copy drop the lock copy so the next build reinstalls."""
    try:
        verify_mathjax(es5.parent, manifest)
    except BookBuildError:
        (vendor_dir / "package-lock.json").unlink(missing_ok=True)
        raise


def load_toc(path: Path = BOOK_DIR / "_toc.yml") -> dict[str, Any]:
    """Read a Jupyter Book ``jb-book`` table of contents.

    Parameters
    ----------
    path : Path
        The ``_toc.yml`` file.

    Returns
    -------
    dict
        The parsed TOC, with keys ``format``, ``root`` and ``parts``.
    """
    toc = yaml.safe_load(path.read_text(encoding="utf-8"))
    if not isinstance(toc, dict) or toc.get("format") != "jb-book" or "root" not in toc:
        raise BookBuildError(f"{path} is not a jb-book table of contents with a root")
    return toc


def toc_files(toc: dict[str, Any]) -> list[str]:
    """List the page names of a TOC in reading order (without suffixes).

    Parameters
    ----------
    toc : dict
        A ``jb-book`` TOC as returned by :func:`load_toc`.

    Returns
    -------
    list of str
        The root first, then every chapter of every part.
    """
    files = [str(toc["root"])]
    for part in toc.get("parts", []):
        files.extend(str(chapter["file"]) for chapter in part.get("chapters", []))
    return files


def _page_exists(source_dir: Path, name: str) -> bool:
    return any((source_dir / f"{name}{suffix}").is_file() for suffix in PAGE_SUFFIXES)


def filter_toc(toc: dict[str, Any], source_dir: Path) -> dict[str, Any]:
    """Keep only the chapters whose page exists in ``source_dir``; drop empty parts.

    Parameters
    ----------
    toc : dict
        A ``jb-book`` TOC as returned by :func:`load_toc`.
    source_dir : Path
        The (staged) book source folder the TOC's paths are relative to.

    Returns
    -------
    dict
        A new TOC; the order of the remaining pages is unchanged.

    Raises
    ------
    BookBuildError
        If the root page itself is missing.
    """
    if not _page_exists(source_dir, str(toc["root"])):
        raise BookBuildError(f"the book's root page {toc['root']!r} is missing in {source_dir}")
    out = copy.deepcopy(toc)
    parts = []
    for part in out.get("parts", []):
        chapters = [c for c in part.get("chapters", []) if _page_exists(source_dir, c["file"])]
        if chapters:
            parts.append({**part, "chapters": chapters})
    out["parts"] = parts
    if not parts:
        out.pop("parts")
    return out


def unlisted_notebooks(toc: dict[str, Any], notebooks_dir: Path | None = None) -> list[str]:
    """Names of ``notebooks/*.md`` files that the TOC does not list.

    Parameters
    ----------
    toc : dict
        A ``jb-book`` TOC as returned by :func:`load_toc`.
    notebooks_dir : Path, optional
        Folder of the notebooks; the repository's ``notebooks/`` by default.

    Returns
    -------
    list of str
        File names, sorted; empty when every notebook has a place in the book.
    """
    notebooks_dir = NOTEBOOKS_DIR if notebooks_dir is None else notebooks_dir
    listed = set(toc_files(toc))
    found = sorted(notebooks_dir.glob("*.md")) if notebooks_dir.is_dir() else []
    return [p.name for p in found if f"notebooks/{p.stem}" not in listed]


def stage_source(stage: Path, mathjax_es5: Path, notebooks_dir: Path | None = None) -> Path:
    """Assemble the book's source tree in ``stage`` (emptied first).

    Parameters
    ----------
    stage : Path
        Folder to (re)create.
    mathjax_es5 : Path
        MathJax's ``es5`` folder, from :func:`ensure_mathjax`.
    notebooks_dir : Path, optional
        Folder of the notebooks; the repository's ``notebooks/`` by default.

    Returns
    -------
    Path
        ``stage``.

    Raises
    ------
    BookBuildError
        If a notebook is not listed in ``book/_toc.yml``.
    """
    notebooks_dir = NOTEBOOKS_DIR if notebooks_dir is None else notebooks_dir
    toc = load_toc()
    missing = unlisted_notebooks(toc, notebooks_dir)
    if missing:
        names = ", ".join(f"notebooks/{n}" for n in missing)
        raise BookBuildError(
            f"{names} not listed in book/_toc.yml; add `- file: notebooks/<name>` "
            "(without .md) to the part where the page belongs"
        )
    if stage.exists():
        shutil.rmtree(stage)
    shutil.copytree(BOOK_DIR, stage, ignore=lambda d, names: NOT_STAGED & set(names))
    nb_stage = stage / "notebooks"
    nb_stage.mkdir()
    if notebooks_dir.is_dir():
        for nb in sorted(notebooks_dir.glob("*.md")):
            shutil.copy2(nb, nb_stage / nb.name)
    staged_toc = filter_toc(toc, stage)
    header = "# Written by book/build.py from book/_toc.yml: pages that exist only.\n"
    (stage / "_toc.yml").write_text(
        header + yaml.safe_dump(staged_toc, sort_keys=False), encoding="utf-8"
    )
    mathjax_dir = stage / MATHJAX_EXTRA / "_static" / "mathjax"
    mathjax_dir.mkdir(parents=True)
    for entry in sorted(mathjax_es5.iterdir()):
        if entry.name not in MATHJAX_UNUSED:
            (mathjax_dir / entry.name).symlink_to(entry.resolve())
    return stage


def _myst_notebook(path: Path) -> Any | None:
    """The notebook of a staged MyST page that has code cells, else None (plain Markdown)."""
    if path.suffix != ".md" or not path.is_file():
        return None
    nb = jupytext.read(path)
    fmt = nb.metadata.get("jupytext", {}).get("text_representation", {}).get("format_name")
    # the test myst-nb applies: a jupytext "myst" header makes a page a notebook
    if fmt != "myst" or "kernelspec" not in nb.metadata:
        return None
    return nb if any(cell.cell_type == "code" for cell in nb.cells) else None


def _execution_settings(stage: Path) -> dict[str, Any]:
    """The ``execute`` section of the staged ``_config.yml``, with myst-nb's defaults."""
    config = yaml.safe_load((stage / "_config.yml").read_text(encoding="utf-8")) or {}
    settings = {"execute_notebooks": "auto", "timeout": 30, "allow_errors": False}
    settings.update(config.get("execute") or {})
    return settings


def _cell_failure(name: str, nb: Any, exc: BaseException, tail: int = 25) -> str:
    """One line naming the notebook, the cell and its error, then the traceback's tail."""
    code_cells = [cell for cell in nb.cells if cell.cell_type == "code"]
    failed = next(
        (
            (number, cell)
            for number, cell in enumerate(code_cells, start=1)
            if any(out.get("output_type") == "error" for out in cell.get("outputs", []))
        ),
        None,
    )
    if isinstance(exc, CellExecutionError):
        error = f"{exc.ename}: {exc.evalue}"
    else:  # a timeout or a dead kernel
        error = f"{type(exc).__name__}: {str(exc).strip().splitlines()[0] if str(exc) else ''}"
    where = ""
    if failed is not None:
        first = failed[1].source.strip().splitlines()
        where = f" in code cell {failed[0]}" + (f" ({first[0][:60]!r})" if first else "")
    lines = _ANSI.sub("", str(exc)).rstrip().splitlines()
    return f"notebook {name} failed{where}: {error}\n" + "\n".join(
        ["    " + line for line in lines[-tail:]]
    )


def _execute_page(
    stage: Path, name: str, settings: dict[str, Any], env: dict[str, str]
) -> tuple[str, float, Any, str | None]:
    """Execute one staged notebook, in its folder as ``run_in_temp: false`` says.

    Returns the page's name, the time it took [s], the executed notebook and the failure
    message (None on success).
    """
    path = stage / name
    nb = _myst_notebook(path)
    start = time.perf_counter()
    execution = nb.metadata.get("execution", {})  # per-notebook overrides, as myst-nb allows
    with tempfile.TemporaryDirectory() as tmp:
        cwd = tmp if settings.get("run_in_temp") else str(path.parent)
        client = NotebookClient(
            nb,
            timeout=execution.get("timeout", settings["timeout"]),
            allow_errors=execution.get("allow_errors", settings["allow_errors"]),
            resources={"metadata": {"path": cwd}},
            # timing metadata in the cells would change the hash that myst-nb matches
            record_timing=False,
        )
        try:
            # one event loop per worker thread; each kernel is a process of its own
            asyncio.run(client.async_execute(env=env))
        except Exception as exc:  # noqa: BLE001 - reported with the notebook's name
            return name, time.perf_counter() - start, nb, _cell_failure(name, nb, exc)
    return name, time.perf_counter() - start, nb, None


def execute_notebooks(
    stage: Path,
    env: dict[str, str],
    cache_dir: Path,
    jobs: int = 1,
    times_file: Path | None = None,
) -> dict[str, float]:
    """Execute the staged notebooks, ``jobs`` at a time, into a new jupyter-cache.

    Every page of the staged TOC that is a MyST notebook with code cells is read with
    jupytext and executed with nbclient in its staged folder (``run_in_temp: false``), with
    the timeout and ``allow_errors`` of ``execute`` in ``_config.yml``. The executed
    notebooks go into the jupyter-cache ``cache_dir`` (emptied first), where myst-nb's
    ``execute_notebooks: cache`` finds them by their code cells: the pages stay the staged
    ``.md`` files. Plain Markdown pages are not executed. The longest notebooks of the
    previous build (``times_file``) start first, then the largest files.

    Parameters
    ----------
    stage : Path
        The staged source, from :func:`stage_source`.
    env : dict
        Environment of the kernels (``SLIPGAIT_RESULTS`` among them).
    cache_dir : Path
        The jupyter-cache folder to (re)create.
    jobs : int, optional
        Number of notebooks executed at once (each in its own kernel process).
    times_file : Path, optional
        JSON file of each notebook's execution time [s], read to order the work and
        rewritten when every notebook succeeded.

    Returns
    -------
    dict
        Execution time [s] of each executed page (its staged path, e.g. ``notebooks/x.md``).

    Raises
    ------
    BookBuildError
        If a notebook raises (after the others have run): one line per failed notebook
        naming it, its cell and the error, followed by the traceback's last lines.
    """
    settings = _execution_settings(stage)
    pages = [
        f"{name}.md"
        for name in toc_files(load_toc(stage / "_toc.yml"))
        if _myst_notebook(stage / f"{name}.md") is not None
    ]
    known: dict[str, float] = {}
    if times_file is not None and times_file.is_file():
        known = json.loads(times_file.read_text(encoding="utf-8"))
    # longest first (previous build's times; unknown ones first, larger files first)
    pages.sort(key=lambda p: (-known.get(p, float("inf")), -(stage / p).stat().st_size))
    if cache_dir.exists():
        shutil.rmtree(cache_dir)
    cache = get_cache(str(cache_dir))
    times: dict[str, float] = {}
    failures = []
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(_execute_page, stage, page, settings, env) for page in pages]
        for future in as_completed(futures):
            name, seconds, nb, failure = future.result()
            times[name] = round(seconds, 2)
            print(f"{'failed' if failure else 'executed'} {name} in {seconds:.1f} s", flush=True)
            if failure:
                failures.append(failure)
                continue
            # written here, in one thread: the cache is one SQLite database
            bundle = CacheBundleIn(nb, str(stage / name), data={"execution_seconds": seconds})
            cache.cache_notebook_bundle(bundle, check_validity=False, overwrite=True)
    if failures:
        raise BookBuildError("\n".join(sorted(failures)))
    if times_file is not None:
        times_file.write_text(json.dumps(times, indent=1, sort_keys=True) + "\n")
    return times


def _config_from_cache(stage: Path, cache_dir: Path) -> None:
    """Make the staged ``_config.yml`` take the outputs from ``cache_dir``, never execute."""
    path = stage / "_config.yml"
    config = yaml.safe_load(path.read_text(encoding="utf-8"))
    config.setdefault("execute", {}).update(execute_notebooks="cache", cache=str(cache_dir))
    header = "# Written by book/build.py from book/_config.yml: outputs from the cache.\n"
    path.write_text(header + yaml.safe_dump(config, sort_keys=False), encoding="utf-8")


def unexecuted_pages(cache_dir: Path) -> list[str]:
    """Notebooks that myst-nb had to execute itself (not matched in ``cache_dir``).

    myst-nb adds a notebook to the cache's project before executing it; the build's own
    executions never do. Empty when every page's outputs came from :func:`execute_notebooks`.
    """
    return sorted(record.uri for record in get_cache(str(cache_dir)).list_project_records())


def _jobs(value: Any) -> int:
    """A positive number of parallel notebook executions, or a one-line ValueError."""
    try:
        jobs = int(str(value), 10)
    except ValueError:
        jobs = 0
    if jobs < 1:
        raise ValueError(f"--jobs must be a positive integer, got {str(value)!r}")
    return jobs


def build_book(
    results_dir: Path, out_dir: Path, *, notebooks_dir: Path | None = None, jobs: int = 1
) -> Path:
    """Build the HTML book with warnings as errors and notebooks executed.

    Parameters
    ----------
    results_dir : Path
        Folder holding the workflow's datasets; notebooks read it through the
        environment variable ``SLIPGAIT_RESULTS`` (passed as an absolute path).
    out_dir : Path
        Build root: the staged source goes to ``out_dir/_build/source`` and the HTML to
        ``out_dir/_build/html`` (both replaced); ``out_dir/_build/notebook_times.json``
        keeps each notebook's execution time [s], so the next build starts the longest first.
    notebooks_dir : Path, optional
        Folder of the notebooks; the repository's ``notebooks/`` by default.
    jobs : int, optional
        Number of notebooks executed at once (:func:`execute_notebooks`); the HTML does not
        depend on it.

    Returns
    -------
    Path
        The HTML folder (it contains ``index.html``).

    Raises
    ------
    ValueError
        If ``results_dir`` is not an existing folder or ``jobs`` is not a positive integer.
    BookBuildError
        If npm, staging, a notebook or Jupyter Book fails (any warning counts as a failure).
    """
    jobs = _jobs(jobs)
    results_dir = Path(results_dir).resolve()
    if not results_dir.is_dir():
        raise ValueError(f"results folder {str(results_dir)!r} does not exist")
    build_dir = Path(out_dir).resolve() / "_build"
    stage = stage_source(build_dir / "source", ensure_mathjax(), notebooks_dir)
    html_dir = build_dir / "html"
    for stale in (html_dir, build_dir / ".doctrees"):
        if stale.exists():
            shutil.rmtree(stale)
    env = dict(os.environ)
    env["SLIPGAIT_RESULTS"] = str(results_dir)
    env["SLIPGAIT_REPO_ROOT"] = str(REPO_ROOT)
    env.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")
    cache_dir = build_dir / ".jupyter_cache"
    executed_here = _execution_settings(stage)["execute_notebooks"] != "off"
    if executed_here:
        # Executed here, in parallel, instead of one after another by myst-nb; the kernel
        # ("python3", whose kernel.json says "python") is this interpreter.
        execute_notebooks(stage, env, cache_dir, jobs, build_dir / "notebook_times.json")
        _config_from_cache(stage, cache_dir)
    cmd = [
        sys.executable,
        "-c",
        "from jupyter_book.cli.main import main; main()",
        "build",
        str(stage),
        "--path-output",
        str(build_dir.parent),
        "--warningiserror",
        "--keep-going",
        "--all",
    ]
    done = subprocess.run(cmd, env=env, check=False)
    if done.returncode != 0 or not (html_dir / "index.html").is_file():
        raise BookBuildError(
            f"jupyter-book build failed (exit {done.returncode}); the first warning or "
            "error in the output above is the cause" + _notebook_errors(html_dir)
        )
    late = unexecuted_pages(cache_dir) if executed_here else []
    if late:  # right pages, but executed one after another: the cache missed them
        print(f"book: myst-nb executed {', '.join(late)} again (no cache match)", file=sys.stderr)
    return html_dir


def _notebook_errors(html_dir: Path, tail: int = 25) -> str:
    """The last lines of each notebook's saved traceback (myst-nb writes reports/*.err.log).

    Only when myst-nb executed a notebook itself (``execute_notebooks`` left on in a
    staged configuration that build.py did not execute first).
    """
    logs = sorted((html_dir / "reports").rglob("*.err.log")) if html_dir.is_dir() else []
    text = ""
    for log in logs:
        raw = log.read_text(encoding="utf-8", errors="replace")
        lines = _ANSI.sub("", raw).rstrip().splitlines()
        text += f"\n\n--- {log.relative_to(html_dir)} (last {tail} lines) ---\n"
        text += "\n".join(lines[-tail:])
    return text


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point: ``python book/build.py [--results DIR] [--out DIR] [--jobs N]``.

    ``--jobs N`` executes N notebooks at once (default: the CPUs this process may use).
    ``--notebooks DIR`` builds the book with the notebooks of another folder (for example
    a subset of the chapters while writing one).

    Parameters
    ----------
    argv : list of str, optional
        Arguments without the program name; ``sys.argv[1:]`` by default.

    Returns
    -------
    int
        Exit status: 0 when the book was built, 2 for a bad ``--jobs``, 1 otherwise.
    """
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--results",
        type=Path,
        default=Path(os.environ.get("SLIPGAIT_RESULTS", "results")),
        help="folder with the workflow's datasets (default: $SLIPGAIT_RESULTS or results/)",
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=BOOK_DIR,
        help="build root; the HTML goes to OUT/_build/html (default: book/)",
    )
    parser.add_argument(
        "--notebooks",
        type=Path,
        default=NOTEBOOKS_DIR,
        help="folder of the MyST notebooks to include (default: the repository's notebooks/)",
    )
    parser.add_argument(
        "--jobs",
        default=str(len(os.sched_getaffinity(0))),
        metavar="N",
        help="notebooks executed at once, each in its own kernel (default: the CPUs this "
        "process may use)",
    )
    parser.add_argument(
        "--write-mathjax-manifest",
        action="store_true",
        help="rewrite book/mathjax.sha256 from the locked MathJax tarball in npm's cache",
    )
    args = parser.parse_args(argv)
    if args.write_mathjax_manifest:
        try:
            print(f"wrote {write_mathjax_manifest()}")
        except BookBuildError as exc:
            print(f"book build failed: {exc}", file=sys.stderr)
            return 1
        return 0
    try:
        jobs = _jobs(args.jobs)
    except ValueError as exc:
        print(f"book build: {exc}", file=sys.stderr)
        return 2
    try:
        html = build_book(args.results, args.out, notebooks_dir=args.notebooks, jobs=jobs)
    except (BookBuildError, ValueError) as exc:
        print(f"book build failed: {exc}", file=sys.stderr)
        return 1
    print(f"book built: {html / 'index.html'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
