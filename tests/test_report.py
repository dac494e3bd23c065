"""The reproduction report (``make report``, ``pullin.paper.report``) in a real browser.

The quick profile's notebooks are executed once per test session (``quick_run`` in
conftest.py, which tests/test_notebooks.py checks too), the report is built from them into a
temporary folder, twice
(the bytes must agree), and Debian's headless Chromium, driven by playwright with the flags of
tests/chromium.py, opens the index and every page from file://: every <img> loads, every
link is relative and resolves inside the build (anchors included), nothing is fetched from
elsewhere, no console errors, the code is folded and the toggle unfolds it. A screenshot of
the index goes to $PULLIN_SCREENSHOTS if set."""

import html
import json
import os
import re
import urllib.parse
from pathlib import Path

import nbformat
import pytest
from playwright.sync_api import sync_playwright

import chromium
from pullin.paper.machine import machine_facts, machine_line
from pullin.paper.pipeline import ROOT, figure_dir, notebooks
from pullin.paper.report import (
    build,
    commit,
    notebook_table,
    results_sections,
    run_date,
    sentence,
)

PROFILE = "quick"


@pytest.fixture(scope="module")
def executed(quick_run) -> Path:
    """The quick profile's executed notebooks (``quick_run``: every notebook, fresh cache)."""
    base, errors = quick_run
    failed = {k: v for k, v in errors.items() if v is not None}
    if failed:
        pytest.fail(f"notebooks failed under the quick profile: {failed}")
    return base / "executed"


@pytest.fixture(scope="module")
def report(executed, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("report")
    build(PROFILE, out, executed=executed)
    return out


def _text(markup: str) -> str:
    """Markup as the words a reader sees (tags dropped, entities decoded, spaces joined)."""
    return " ".join(html.unescape(re.sub(r"<[^>]+>", " ", markup)).split())


def test_the_readme_is_the_one_source_of_the_index(report):
    readme = (ROOT / "README.md").read_text()
    sections = notebook_table(readme)
    assert [s.notebook for s in sections] == [nb.stem for nb in notebooks()]
    index = _text((report / "index.html").read_text())
    for s in sections:
        assert s.finding.strip(), f"README.md: {s.notebook} has no finding"
        assert _text(sentence(s.finding).replace("`", "")) in index, s.notebook
    for heading, body in results_sections(readme):
        assert heading in index
        for row in re.findall(r"^\| ([^|`*]+?) \|", body, flags=re.M)[2:]:
            assert row.strip() in index, row  # the first cell of each table row
    pages = sorted(p.name for p in report.glob("*.html"))
    assert pages == sorted(["index.html", *(f"{nb.stem}.html" for nb in notebooks())])


def test_pages_carry_the_commit_the_date_and_the_cpu_of_the_run(report, executed):
    """Each page's run box: when the run finished, after how long, on which CPU (its model and
    vector extensions, as /proc/cpuinfo names them), at which commit."""
    revision = commit()
    cpu = machine_facts()
    for nb in notebooks():
        page = (report / f"{nb.stem}.html").read_text()
        ran = nbformat.read(executed / f"{nb.stem}.ipynb", as_version=4)
        assert f"run finished {run_date(ran.metadata.papermill.end_time)}" in page
        assert f"on {html.escape(machine_line(cpu))}" in page
        assert cpu["cpu"] and all(e in page for e in cpu["extensions"])
        assert revision in page
    assert revision in (report / "index.html").read_text()


def test_a_rebuild_from_the_same_run_is_byte_identical(report, executed, tmp_path):
    build(PROFILE, tmp_path, executed=executed)
    for page in report.glob("*.html"):
        assert (tmp_path / page.name).read_bytes() == page.read_bytes(), page.name


def test_the_readme_table_is_read_with_pipes_in_code():
    readme = (
        "# x\n\n| notebook | reproduces | finding | outputs |\n| --- | --- | --- | --- |\n"
        "| `01_a` | `x|x` | holds | `a` |\n"
    )
    (row,) = notebook_table(readme)
    assert (row.notebook, row.reproduces, row.finding, row.outputs) == (
        "01_a",
        "`x|x`",
        "holds",
        "`a`",
    )
    with pytest.raises(ValueError, match="finding"):
        notebook_table("| notebook | reproduces | outputs |\n| --- | --- | --- |\n| a | b | c |\n")


_COLLECT = """() => ({
  images: Array.from(document.images, i => ({
    alt: i.alt, src: (i.getAttribute('src') || '').slice(0, 32),
    ok: i.complete && i.naturalWidth > 0
  })),
  links: Array.from(document.querySelectorAll('a[href]'), a => a.getAttribute('href')),
  ids: Array.from(document.querySelectorAll('[id]'), e => e.id),
  figures: Array.from(document.querySelectorAll('figure.pullin-figure'), f => f.id),
  external: Array.from(document.querySelectorAll('script[src], link[href], iframe, embed, object'),
                       e => e.outerHTML.slice(0, 120)),
})"""


def _check_links(name, links, ids, report, problems):
    for href in links:
        if href.startswith("data:"):
            if not href.startswith("data:text/csv;base64,"):
                problems.append(f"{name}: unexpected data link {href[:40]}")
            continue
        parts = urllib.parse.urlsplit(href)
        if parts.scheme or parts.netloc or parts.path.startswith("/"):
            problems.append(f"{name}: {href} is not a relative link")
            continue
        target = (report / name).parent / urllib.parse.unquote(parts.path) if parts.path else None
        target = (target or report / name).resolve()
        if report.resolve() not in target.parents or not target.is_file():
            problems.append(f"{name}: {href} points at {target}, not a file of the build")
            continue
        # a browser looks for the fragment as written, then percent-decoded (HTML's rule)
        known = ids.get(target.name, ())
        fragment = parts.fragment
        if fragment and fragment not in known and urllib.parse.unquote(fragment) not in known:
            problems.append(f"{name}: {href}: no id {fragment!r} in {target.name}")


def test_the_report_in_chromium(report):
    names = ["index.html", *(f"{nb.stem}.html" for nb in notebooks())]
    problems: list[str] = []
    found: dict[str, dict] = {}
    with sync_playwright() as p:
        browser = chromium.launch(p)
        try:
            page = browser.new_page(viewport={"width": 1300, "height": 900})
            current = {"name": ""}
            page.on(
                "console",
                lambda m: m.type == "error" and problems.append(f"{current['name']}: {m.text}"),
            )
            page.on("pageerror", lambda e: problems.append(f"{current['name']}: {e}"))
            page.on(
                "request",
                lambda r: (
                    r.url.startswith(("file:", "data:"))
                    or problems.append(f"{current['name']}: fetched {r.url}")
                ),
            )
            page.on("requestfailed", lambda r: problems.append(f"failed: {r.url[:80]}"))
            for name in names:
                current["name"] = name
                page.goto((report / name).as_uri(), wait_until="load")
                found[name] = page.evaluate(_COLLECT)
                if name == "index.html":
                    target = os.environ.get("PULLIN_SCREENSHOTS")
                    if target:
                        Path(target).mkdir(parents=True, exist_ok=True)
                        page.screenshot(path=str(Path(target) / "report-index.png"), full_page=True)
                    continue
                # the code is folded, and the button unfolds and folds it again
                code = page.locator("details.code pre").first
                assert page.locator("details.code[open]").count() == 0, name
                assert code.is_hidden(), name
                page.locator("#toggle-code").click()
                assert code.is_visible(), name
                page.locator("#toggle-code").click()
                assert code.is_hidden(), name
        finally:
            browser.close()

    ids = {name: set(f["ids"]) for name, f in found.items()}
    for name, f in found.items():
        problems += [f"{name}: {e}" for e in f["external"]]
        for image in f["images"]:
            if not image["ok"]:
                problems.append(f"{name}: image {image['alt']!r} did not load")
            if not image["src"].startswith("data:image/"):
                problems.append(f"{name}: image {image['alt']!r} is not embedded")
        _check_links(name, f["links"], ids, report, problems)
    # every figure a notebook wrote is on its page
    for nb in notebooks():
        manifest = json.loads((figure_dir(PROFILE) / f"{nb.stem}.manifest.json").read_text())
        pngs = sorted(f"fig-{n[:-4]}" for n in manifest["files"] if n.endswith(".png"))
        shown = found[f"{nb.stem}.html"]["figures"]
        assert pngs and sorted(shown) == pngs, (nb.stem, shown, pngs)
    index_links = set(found["index.html"]["links"])
    assert {f"{nb.stem}.html" for nb in notebooks()} <= index_links
    assert not problems, "\n".join(problems)
