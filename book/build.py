"""Build the slipgait Jupyter Book, offline, with warnings as errors.

The book's sources are spread over two folders: the pages of ``book/`` (configuration,
introduction, API, CLI and reproduction pages) and the MyST markdown notebooks of the
repository's ``notebooks/`` folder. Jupyter Book 1 only builds files inside its source
folder, so this script stages one source tree and builds it:

1. ``npm ci`` installs MathJax 3 (``book/package.json``, ``book/package-lock.json``) into
   ``book/_vendor/node_modules``; skipped when it is already installed from the same lock.
2. ``<out>/_build/source`` receives a copy of ``book/`` and of ``notebooks/*.md`` (as
   ``notebooks/<name>.md``), a ``_toc.yml`` that keeps only the pages of ``book/_toc.yml``
   whose file exists, and ``_mathjax_extra/_static/mathjax/`` linking to MathJax's files.
3. ``jupyter-book build --warningiserror --keep-going --all`` builds it into
   ``<out>/_build/html``; notebooks are executed with ``SLIPGAIT_RESULTS`` (the results
   folder) and ``SLIPGAIT_REPO_ROOT`` (the repository) in their environment.

Usage::

    python book/build.py --results results        # HTML in book/_build/html
    SLIPGAIT_RESULTS=results python book/build.py

The exit status is non-zero when any step fails, including any Sphinx warning or a
notebook cell that raises.

Adding a chapter: write ``notebooks/<name>.md`` as a MyST markdown notebook (jupytext header
with ``format_name: myst`` and the ``python3`` kernelspec, cells in ``{code-cell} ipython3``
fences) that reads its data from ``os.environ["SLIPGAIT_RESULTS"]``, and list it as
``- file: notebooks/<name>`` in ``book/_toc.yml`` (the eleven planned chapters are listed
already). A notebook missing from the TOC stops the build with a message naming it.
"""

from __future__ import annotations

import argparse
import copy
import fcntl
import filecmp
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import yaml

BOOK_DIR = Path(__file__).resolve().parent
REPO_ROOT = BOOK_DIR.parent
NOTEBOOKS_DIR = REPO_ROOT / "notebooks"
VENDOR_DIR = BOOK_DIR / "_vendor"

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
        ".gitignore",
        "__pycache__",
        ".ipynb_checkpoints",
    }
)
PAGE_SUFFIXES = (".md", ".ipynb", ".rst")
_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")


class BookBuildError(RuntimeError):
    """A step of the book build failed; the message says which and why."""


def ensure_mathjax(vendor_dir: Path = VENDOR_DIR) -> Path:
    """Install MathJax with ``npm ci`` unless the locked version is already installed.

    Parameters
    ----------
    vendor_dir : Path
        Folder that receives copies of ``book/package.json`` and ``book/package-lock.json``
        and the ``node_modules`` folder.

    Returns
    -------
    Path
        MathJax's ``es5`` folder (it contains ``tex-mml-chtml.js``).

    Raises
    ------
    BookBuildError
        If npm is missing or ``npm ci`` fails.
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
        if not (es5 / MATHJAX_ENTRY).is_file():
            raise BookBuildError(f"npm installed MathJax without {MATHJAX_ENTRY} in {es5}")
    return es5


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


def build_book(results_dir: Path, out_dir: Path, *, notebooks_dir: Path | None = None) -> Path:
    """Build the HTML book with warnings as errors and notebooks executed.

    Parameters
    ----------
    results_dir : Path
        Folder holding the workflow's datasets; notebooks read it through the
        environment variable ``SLIPGAIT_RESULTS`` (passed as an absolute path).
    out_dir : Path
        Build root: the staged source goes to ``out_dir/_build/source`` and the HTML to
        ``out_dir/_build/html`` (both replaced).
    notebooks_dir : Path, optional
        Folder of the notebooks; the repository's ``notebooks/`` by default.

    Returns
    -------
    Path
        The HTML folder (it contains ``index.html``).

    Raises
    ------
    ValueError
        If ``results_dir`` is not an existing folder.
    BookBuildError
        If npm, staging or Jupyter Book fails (any warning counts as a failure).
    """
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
    # Run Jupyter Book with this interpreter, so the notebook kernel ("python3", whose
    # kernel.json says "python") is this interpreter too.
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
    return html_dir


def _notebook_errors(html_dir: Path, tail: int = 25) -> str:
    """The last lines of each notebook's saved traceback (myst-nb writes reports/*.err.log)."""
    logs = sorted((html_dir / "reports").rglob("*.err.log")) if html_dir.is_dir() else []
    text = ""
    for log in logs:
        raw = log.read_text(encoding="utf-8", errors="replace")
        lines = _ANSI.sub("", raw).rstrip().splitlines()
        text += f"\n\n--- {log.relative_to(html_dir)} (last {tail} lines) ---\n"
        text += "\n".join(lines[-tail:])
    return text


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point: ``python book/build.py [--results DIR] [--out DIR]``.

    ``--notebooks DIR`` builds the book with the notebooks of another folder (for example
    a subset of the chapters while writing one).

    Parameters
    ----------
    argv : list of str, optional
        Arguments without the program name; ``sys.argv[1:]`` by default.

    Returns
    -------
    int
        Exit status: 0 when the book was built, 1 otherwise.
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
    args = parser.parse_args(argv)
    try:
        html = build_book(args.results, args.out, notebooks_dir=args.notebooks)
    except (BookBuildError, ValueError) as exc:
        print(f"book build failed: {exc}", file=sys.stderr)
        return 1
    print(f"book built: {html / 'index.html'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
