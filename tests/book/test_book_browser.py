"""Every page of the built book, opened from file:// in headless Chromium, works offline.

Checks per page: no request fails and none leaves the machine (any http(s) request is a
failure, the book must work offline); no JavaScript error; every image loads; MathJax has
typeset every formula (no raw TeX delimiters left, no MathJax error); no notebook output is
an error traceback. Uses Debian's /usr/bin/chromium (CI installs it with apt), never a
browser downloaded by ``playwright install``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import pytest

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking"]
LOCAL_SCHEMES = ("file:", "data:", "blob:", "about:")
TIMEOUT_MS = 60_000
REFRESH = re.compile(r'<meta http-equiv="refresh" content="0; url=([^"]+)"', re.IGNORECASE)

# Text nodes outside code, scripts and typeset math that still hold TeX delimiters.
RAW_TEX_JS = r"""() => {
  const skip = new Set(['PRE', 'CODE', 'SCRIPT', 'STYLE', 'TEXTAREA', 'MJX-CONTAINER']);
  const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
  const found = [];
  for (let n = walker.nextNode(); n; n = walker.nextNode()) {
    let el = n.parentElement, code = false;
    while (el) { if (skip.has(el.tagName)) { code = true; break; } el = el.parentElement; }
    if (!code && /\\\(|\\\[|\$\$/.test(n.textContent)) found.push(n.textContent.slice(0, 80));
  }
  return found;
}"""

IMAGES_JS = """async () => {
  const imgs = [...document.images];
  for (const img of imgs) {
    img.loading = 'eager';
    if (!img.complete) {
      await new Promise(done => {
        img.addEventListener('load', done, {once: true});
        img.addEventListener('error', done, {once: true});
      });
    }
  }
  return imgs.map(img => ({src: img.currentSrc || img.src, width: img.naturalWidth}));
}"""

MATH_JS = """() => ({
  math: document.querySelectorAll('.math').length,
  typeset: document.querySelectorAll('.math mjx-container').length,
  untypeset: [...document.querySelectorAll('.math')]
    .filter(el => !el.querySelector('mjx-container')).map(el => el.textContent.slice(0, 80)),
  errors: [...document.querySelectorAll('mjx-merror')].map(el => el.textContent.slice(0, 80)),
})"""

ERROR_OUTPUTS_JS = """() => [...document.querySelectorAll(
    '.cell_output .output.traceback, .cell_output .output.error, .cell_output .output.stderr')]
  .filter(el => !el.classList.contains('stderr')
                || /Traceback|Error|Exception/.test(el.textContent))
  .map(el => el.className + ': ' + el.textContent.slice(0, 200))"""


@dataclass
class PageReport:
    """What one page did in the browser."""

    name: str
    remote_requests: list[str] = field(default_factory=list)
    failed_requests: list[str] = field(default_factory=list)
    js_errors: list[str] = field(default_factory=list)
    images: list[dict] = field(default_factory=list)
    math: dict = field(default_factory=dict)
    raw_tex: list[str] = field(default_factory=list)
    error_outputs: list[str] = field(default_factory=list)
    redirected_to: str | None = None


def _visit(context, page_path: Path, html_dir: Path) -> PageReport:
    report = PageReport(page_path.relative_to(html_dir).as_posix())
    page = context.new_page()

    def on_request(request) -> None:
        if not request.url.startswith(LOCAL_SCHEMES):
            report.remote_requests.append(request.url)

    page.on("request", on_request)
    page.on("requestfailed", lambda r: report.failed_requests.append(f"{r.url} ({r.failure})"))
    page.on("pageerror", lambda exc: report.js_errors.append(str(exc)))
    page.on(
        "console", lambda msg: report.js_errors.append(msg.text) if msg.type == "error" else None
    )
    page.goto(page_path.as_uri(), wait_until="load", timeout=TIMEOUT_MS)
    refresh = REFRESH.search(page_path.read_text(encoding="utf-8"))
    if refresh:
        # index.html only redirects to the root page: follow it, check where it lands.
        target = (page_path.parent / refresh.group(1)).resolve().as_uri()
        page.wait_for_url(target, wait_until="load", timeout=TIMEOUT_MS)
        report.redirected_to = page.url
    if page.query_selector("script[src*='mathjax/']") is not None:
        page.wait_for_function(
            "() => window.MathJax && MathJax.startup && MathJax.startup.promise",
            timeout=TIMEOUT_MS,
        )
        page.evaluate("() => MathJax.startup.promise")
    report.images = page.evaluate(IMAGES_JS)
    page.evaluate("() => document.fonts.ready.then(() => true)")  # MathJax's web fonts
    report.math = page.evaluate(MATH_JS)
    report.raw_tex = page.evaluate(RAW_TEX_JS)
    report.error_outputs = page.evaluate(ERROR_OUTPUTS_JS)
    page.close()
    return report


@pytest.fixture(scope="module")
def reports(book_html: Path, built_pages: list[Path]) -> dict[str, PageReport]:
    """Open every built page once in Chromium and record what happened."""
    if not CHROMIUM.is_file():
        pytest.fail(
            f"{CHROMIUM} not found: the browser test needs Debian's Chromium "
            "(apt-get install -y chromium); it never downloads a browser"
        )
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        try:
            context = browser.new_context()
            out = {r.name: r for r in (_visit(context, pg, book_html) for pg in built_pages)}
            context.close()
        finally:
            browser.close()
    return out


def _problems(reports: dict[str, PageReport], attr: str) -> list[str]:
    return [f"{name}: {item}" for name, r in reports.items() for item in getattr(r, attr)]


def test_every_page_was_opened(reports: dict[str, PageReport], book_html: Path) -> None:
    for name in ("index.html", "intro.html", "notebooks/model.html", "api.html", "cli.html"):
        assert name in reports
    assert reports["index.html"].redirected_to == (book_html / "intro.html").resolve().as_uri()


def test_no_request_leaves_the_machine(reports: dict[str, PageReport]) -> None:
    problems = _problems(reports, "remote_requests")
    assert not problems, "remote requests:\n" + "\n".join(problems)


def test_no_request_fails(reports: dict[str, PageReport]) -> None:
    problems = _problems(reports, "failed_requests")
    assert not problems, "failed requests:\n" + "\n".join(problems)


def test_no_javascript_errors(reports: dict[str, PageReport]) -> None:
    problems = _problems(reports, "js_errors")
    assert not problems, "JavaScript errors:\n" + "\n".join(problems)


def test_every_image_loads(reports: dict[str, PageReport]) -> None:
    broken = [
        f"{name}: {img['src']}"
        for name, r in reports.items()
        for img in r.images
        if img["width"] <= 0
    ]
    assert not broken, "images that did not load:\n" + "\n".join(broken)
    assert reports["notebooks/model.html"].images, "the model page has no figure"


def test_mathjax_typesets_every_formula(reports: dict[str, PageReport]) -> None:
    model = reports["notebooks/model.html"].math
    assert model["math"] > 10 and model["typeset"] >= model["math"]
    problems = [
        f"{name}: not typeset: {text}"
        for name, r in reports.items()
        for text in r.math["untypeset"]
    ]
    problems += [
        f"{name}: MathJax error: {e}" for name, r in reports.items() for e in r.math["errors"]
    ]
    problems += _problems(reports, "raw_tex")
    assert not problems, "\n".join(problems)


def test_no_error_outputs_in_notebook_cells(reports: dict[str, PageReport]) -> None:
    problems = _problems(reports, "error_outputs")
    assert not problems, "error outputs:\n" + "\n".join(problems)
