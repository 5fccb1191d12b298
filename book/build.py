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
3. ``jupyter-book build --warningiserror --keep-going --all`` builds it into
   ``<out>/_build/html``; notebooks are executed with ``SLIPGAIT_RESULTS`` (the results
   folder) and ``SLIPGAIT_REPO_ROOT`` (the repository) in their environment.

Usage::

    python book/build.py --results results        # HTML in book/_build/html
    SLIPGAIT_RESULTS=results python book/build.py
    python book/build.py --write-mathjax-manifest # after changing MathJax's version

``--write-mathjax-manifest`` rewrites ``book/mathjax.sha256`` from the tarball that the lock's
``integrity`` (SHA-512) names, read from npm's cache (``npm cache add mathjax@VERSION`` puts it
there) and checked against that SHA-512 first, so the manifest never comes from a damaged install.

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
from pathlib import Path
from typing import Any

import yaml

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
        html = build_book(args.results, args.out, notebooks_dir=args.notebooks)
    except (BookBuildError, ValueError) as exc:
        print(f"book build failed: {exc}", file=sys.stderr)
        return 1
    print(f"book built: {html / 'index.html'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
