"""Every page of the built book, opened from file:// in headless Chromium, works offline.

Checks per page: no request fails and none leaves the machine (any http(s) request is a
failure, the book must work offline); no JavaScript error; every image loads; MathJax has
typeset every formula (no raw TeX delimiters left, no MathJax error); no notebook output is
an error traceback; no table overflows the article column (it fits, or it scrolls inside its
own box). The intro page states the headline findings of the results the book was built
from, checked here against those datasets. Uses Debian's /usr/bin/chromium (CI installs it
with apt), never a browser downloaded by ``playwright install``.
"""

from __future__ import annotations

import json
import re
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest

from slipgait.analyses.terms import VERDICTS
from slipgait.data import paths
from slipgait.data.io import open_dataset, read_json
from slipgait.vocabulary import Gait

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking"]
LOCAL_SCHEMES = ("file:", "data:", "blob:", "about:")
TIMEOUT_MS = 60_000
REFRESH = re.compile(r'<meta http-equiv="refresh" content="0; url=([^"]+)"', re.IGNORECASE)
#: Slack of the table check [CSS px]: sub-pixel rounding of the layout.
SLACK_PX = 1.0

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

# Every table of the article and the box it is drawn in: the nearest element (the table
# itself or an ancestor inside the article) that scrolls sideways, else the table. The box
# must lie inside the article column; a table wider than that box must scroll in it.
TABLES_JS = """() => {
  const article = document.querySelector('.bd-article');
  if (!article) return {column: null, tables: []};
  const col = article.getBoundingClientRect();
  const tables = [...article.querySelectorAll('table')].map((table, index) => {
    let box = table, scrolls = false;
    for (let el = table; el && el !== article; el = el.parentElement) {
      if (['auto', 'scroll'].includes(getComputedStyle(el).overflowX)) {
        box = el; scrolls = true; break;
      }
    }
    const r = box.getBoundingClientRect();
    return {index, scrolls, left: r.left, right: r.right, clientWidth: box.clientWidth,
            scrollWidth: box.scrollWidth, tableWidth: table.scrollWidth,
            text: table.innerText.slice(0, 60)};
  });
  return {column: {left: col.left, right: col.right, width: article.clientWidth}, tables};
}"""

# The text of the intro's "Headline findings" section (MathJax's own text left out).
HEADLINE_JS = """() => {
  const section = document.querySelector('#headline-findings');
  if (!section) return null;
  const copy = section.cloneNode(true);
  copy.querySelectorAll('mjx-container, .math').forEach(el => el.remove());
  return copy.textContent.replace(/\\s+/g, ' ');
}"""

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
    tables: dict = field(default_factory=dict)
    headline: str | None = None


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
    report.tables = page.evaluate(TABLES_JS)
    report.headline = page.evaluate(HEADLINE_JS)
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


# --------------------------------------------------------------------------- tables


def _overflowing(report: PageReport) -> list[str]:
    """Tables of one page whose box reaches out of the article column, or that are cut."""
    column, out = report.tables.get("column"), []
    for t in report.tables.get("tables", []):
        where = f"{report.name}: table {t['index']} ({t['text']!r})"
        if t["left"] < column["left"] - SLACK_PX or t["right"] > column["right"] + SLACK_PX:
            out.append(
                f"{where}: its box spans [{t['left']:.0f}, {t['right']:.0f}] px, the column "
                f"[{column['left']:.0f}, {column['right']:.0f}] px"
            )
        elif not t["scrolls"] and t["tableWidth"] > t["clientWidth"] + SLACK_PX:
            out.append(f"{where}: {t['tableWidth']} px wide in a {t['clientWidth']} px box")
    return out


def test_no_table_overflows_its_column(reports: dict[str, PageReport]) -> None:
    problems = [p for r in reports.values() for p in _overflowing(r)]
    assert not problems, "tables wider than the article column:\n" + "\n".join(problems)


def test_wide_tables_scroll_inside_their_own_box(reports: dict[str, PageReport]) -> None:
    # The claims page's summary table is wider than the column on any results: the test
    # above must see a table that needs its scrolling box, or it checks nothing.
    wide = [
        (name, t)
        for name, r in reports.items()
        for t in r.tables.get("tables", [])
        if t["tableWidth"] > t["clientWidth"] + SLACK_PX
    ]
    assert wide, "no table of the book is wider than its box: the overflow check saw no case"
    assert all(t["scrolls"] for _, t in wide), [name for name, t in wide if not t["scrolls"]]
    assert any(name == "notebooks/claims.html" for name, _ in wide)


# --------------------------------------------------------------------------- intro


def _expected_headlines(results: Path) -> list[str]:
    """Phrases the intro must state, computed here from the datasets themselves."""
    energy = paths.book_energy(results)
    out = []
    claims_path = paths.result_path(results, energy, paths.CLAIMS)
    if claims_path.is_file():
        claims = read_json(claims_path)["claims"]
        counts = Counter(c["verdict"] for c in claims)
        out.append(f"of its {len(claims)} quantitative claims")
        out += [f"{counts.get(v.value, 0)} {v.value}," for v in VERDICTS[:-1]]
        out.append(f"{counts.get(VERDICTS[-1].value, 0)} {VERDICTS[-1].value}")
    fp_path = paths.result_path(results, energy, paths.FIXED_POINTS)
    if fp_path.is_file():
        summary = json.loads(open_dataset(fp_path).attrs["summary"])
        for g, s in summary.items():
            name = f"{Gait.parse(g).title} ({g})"
            if s["stable_width"] > 0:
                first = s["stable_ranges"][0]
                out.append(f"{name} on [{first['alpha_min']:.2f}°, {first['alpha_max']:.2f}°]")
            else:
                out.append(name)
        if all(s["stable_width"] == 0 for s in summary.values()):
            out.append("no gait has a stable periodic gait")
    regions_path = paths.result_path(results, energy, paths.REGIONS)
    if regions_path.is_file():
        regions = open_dataset(regions_path)
        s = regions["steps"].sel(gait="R").values
        out.append(f"running takes on average {s[s >= 1].mean():.1f} steps")
        ta = regions["transition_alpha"]
        confirmed = ta.attrs.get("direct_check_confirmed")
        found = sum(
            bool(np.isfinite(ta.isel(pair=k).values).any())
            and (confirmed is None or int(confirmed[k]) > 0)
            for k in range(ta.sizes["pair"])
        )
        out.append(f"{found} of the paper's {ta.sizes['pair']} transitions")
    example_path = paths.result_path(results, energy, paths.TRANSITION_EXAMPLE)
    if example_path.is_file():
        printed = next(r for r in read_json(example_path) if r["name"] == "paper_printed")
        out.append(f"takes {printed['search']['max_depth']} of 26 steps")
    return out


def test_intro_states_the_headline_findings(
    reports: dict[str, PageReport], book_results_dir: Path
) -> None:
    text = reports["intro.html"].headline
    assert text, "intro.html has no section 'Headline findings'"
    text = text.replace("\u2019", "'")  # Sphinx's smart quotes
    expected = _expected_headlines(Path(book_results_dir))
    assert len(expected) >= 5, f"the results {book_results_dir} hold too few datasets to check"
    missing = [phrase for phrase in expected if phrase not in text]
    assert not missing, f"the intro's findings do not state {missing}:\n{text}"
