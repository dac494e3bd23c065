"""The reproduction as a readable report: a static site of the executed notebooks.

    python -m pullin.paper.report --profile paper [--out build/report]

(``make report``; ``make report PROFILE=quick`` writes ``build/report/quick/``) reads the
notebooks that ``make figures`` executed into ``build/executed/<profile>/``, the figures and
tables each of them wrote (its ``figure_dir``, listed in ``<notebook>.manifest.json``) and
README.md, and writes

* ``index.html``: what the project is (the README's opening paragraphs), one entry per notebook
  with what it reproduces and its one-line finding (the README's notebook table, columns
  "reproduces" and "finding"), and the README's "Results against the paper" sections. The
  README is the one source of these texts: the report renders it, it keeps no copy;
* ``NN_<section>.html``, one page per notebook: its narrative, every code cell folded in a
  ``<details>`` (closed; a button opens them all), the outputs, each figure the notebook wrote
  (its PNG, embedded after the cell that wrote it; image outputs of the notebook itself are
  kept as they are) and each table (the CSV as an HTML table, with the whole file as a
  download). The default-parameters cell and the explorer cell (interactive sessions only)
  are left out, progress-bar widgets too. A file that is missing or differs from the
  manifest's sha256 (it is not from the run the manifest records) is left out with a warning.

Every page is self-contained (images and tables as data URIs, styles inline, no script or
style from elsewhere) and links only to its neighbours by relative paths, so the folder works
from file:// and from any static host. Each page names the commit (``git rev-parse HEAD``,
"+ local changes" when ``git status`` is not clean) and the date of the run, taken from the
executed notebooks' papermill metadata (``end_time``), never from the clock: rebuilding the
report from the same run and tree gives the same bytes. HTML comes from nbconvert's exporter
with a template of this module built on its ``lab`` cell markup.
"""

from __future__ import annotations

import argparse
import html
import re
import sys
from pathlib import Path

import nbformat
from jinja2 import DictLoader
from nbconvert import HTMLExporter

from ..pipeline import find_root, notebooks
from .pages import _figure_folder, _relative, commit, notebook_title, prepare_notebook, run_date
from .readme import (
    Section,
    markdown,
    markdown_inline,
    notebook_table,
    readme_intro,
    results_sections,
    sentence,
)
from .templates import CSS, PAGE_TEMPLATE, TOGGLE_JS


def _exporter() -> HTMLExporter:
    exporter = HTMLExporter(
        template_name="lab",
        extra_loaders=[DictLoader({"pullin_page.html.j2": PAGE_TEMPLATE})],
    )
    exporter.template_file = "pullin_page.html.j2"
    exporter.exclude_input_prompt = True
    exporter.exclude_output_prompt = True
    return exporter


def _nav(sections: list[Section], current: int | None) -> str:
    links = ['<a href="index.html">index</a>']
    runnable = [s for s in sections if s.executed]
    if current is not None:
        here = runnable.index(sections[current])
        if here > 0:
            prev = runnable[here - 1].notebook
            links.append(f'<a href="{prev}.html" rel="prev">&larr; {prev}</a>')
        if here + 1 < len(runnable):
            nxt = runnable[here + 1].notebook
            links.append(f'<a href="{nxt}.html" rel="next">{nxt} &rarr;</a>')
        links.append('<span class="spacer"></span>')
        links.append(
            '<button id="toggle-code" type="button" aria-pressed="false">show code</button>'
        )
    return '<nav class="top">' + " ".join(links) + "</nav>"


def _of_paper(profile: str) -> str:
    """The findings are the README's, from the paper profile: say so on other profiles."""
    return "" if profile == "paper" else " (README, from the paper profile)"


def _footer(profile: str, revision: str) -> str:
    return (
        "<footer>pullin, reproduction report, profile "
        f"<code>{html.escape(profile)}</code>, commit <code>{html.escape(revision)}</code>. "
        "Built by <code>make report</code> from the notebooks <code>make figures</code> "
        "executed; the interactive explorers of the notebooks need JupyterLab "
        "(<code>make lab</code>).</footer>"
    )


def render_notebook(nb, section: Section, sections: list[Section], profile: str, revision: str):
    """The HTML page of one executed notebook (already shaped by ``prepare_notebook``)."""
    meta = nb.metadata.get("papermill", {})
    params = meta.get("parameters", {})
    duration = meta.get("duration")
    machine = nb.metadata.get("pullin", {}).get("machine")
    run = (
        '<header class="run">'
        f"<code>{html.escape(section.notebook)}</code>, profile <code>{html.escape(profile)}</code>"
        + (
            f" (parameters <code>{html.escape(_relative(params['params_file']))}</code>)"
            if params.get("params_file")
            else ""
        )
        + f"; run finished {html.escape(run_date(section.end_time))}"
        + (f" after {float(duration):.0f} s" if duration is not None else "")
        + (f" on {html.escape(machine)}" if machine else "")
        + f"; commit <code>{html.escape(revision)}</code>.<br>"
        f"Finding{_of_paper(profile)}: {markdown_inline(sentence(section.finding))}</header>"
    )
    resources = {
        "metadata": {"name": section.notebook},
        "pullin": {
            "title": f"{section.notebook}: {section.title}",
            "css": CSS,
            "js": TOGGLE_JS,
            "nav": _nav(sections, sections.index(section)),
            "run": run,
            "footer": _footer(profile, revision),
        },
    }
    body, _ = _exporter().from_notebook_node(nb, resources=resources)
    return body


def _outputs_links(section: Section) -> str:
    """The README's outputs cell with each figure or table name linked to its place."""
    rendered = markdown_inline(section.outputs)

    def link(match: re.Match) -> str:
        name = html.unescape(match.group(1))
        stem, ext = (name[:-4], name[-4:]) if name.endswith((".csv", ".png")) else (name, "")
        anchor = None
        if ext in ("", ".png") and stem in section.figures:
            anchor = f"fig-{stem}"
        elif ext in ("", ".csv") and stem in section.tables:
            anchor = f"table-{stem}"
        if anchor is None or not section.executed:
            return match.group(0)
        return f'<a href="{section.notebook}.html#{anchor}">{match.group(0)}</a>'

    return re.sub(r"<code>([^<]+)</code>", link, rendered)


def render_index(readme: str, sections: list[Section], profile: str, revision: str) -> str:
    title, intro = readme_intro(readme)
    ran = sorted(s.end_time for s in sections if s.end_time)
    if ran:
        first, last = run_date(ran[0]), run_date(ran[-1])
        when = last if first == last else f"between {first} and {last}"
    else:
        when = "unknown"
    items = []
    for s in sections:
        name = html.escape(s.notebook)
        heading = (
            f'<a href="{name}.html">{name}</a>: {html.escape(s.title)}'
            if s.executed
            else f'{name} <span class="missing">(not executed for this profile)</span>'
        )
        items.append(
            f'<li id="{name}"><h3>{heading}</h3>'
            f'<p class="finding">{markdown_inline(sentence(s.finding))}</p>'
            f'<p class="reproduces">Reproduces: {markdown_inline(s.reproduces)}</p>'
            + (f'<p class="outputs">Outputs: {_outputs_links(s)}</p>' if s.outputs else "")
            + "</li>"
        )
    results = "".join(
        f'<h2 id="results-{i}">{html.escape(heading)}</h2>\n{markdown(body)}'
        for i, (heading, body) in enumerate(results_sections(readme), start=1)
    )
    toc = "".join(
        f'<a href="#results-{i}">{html.escape(h)}</a>'
        for i, (h, _) in enumerate(results_sections(readme), start=1)
    )
    return (
        '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f"<title>{html.escape(title)}: the reproduction, notebook by notebook</title>\n"
        f"<style>{CSS}</style>\n</head>\n<body>\n"
        '<nav class="top"><a href="index.html">index</a> <a href="#sections">sections</a> '
        f"{toc}</nav>\n"
        f"<main>\n<h1>{html.escape(title)}: the reproduction, notebook by notebook</h1>\n"
        f"{markdown(intro)}\n"
        '<header class="run">'
        f"Profile <code>{html.escape(profile)}</code>: the notebooks were executed by "
        f"<code>make figures</code> (papermill), finished {html.escape(when)}; "
        f"commit <code>{html.escape(revision)}</code>.</header>\n"
        '<h2 id="sections">Sections</h2>\n'
        "<p>One notebook per section of the paper, with its finding"
        f"{_of_paper(profile)}; each page has the narrative, the figures and tables of this "
        "run, and the code folded.</p>\n"
        f'<ul class="sections">{"".join(items)}</ul>\n{results}\n</main>\n'
        f"{_footer(profile, revision)}\n</body>\n</html>\n"
    )


# -- the site --------------------------------------------------------------------------------


def default_out(profile: str, root: Path | None = None) -> Path:
    """build/report for the paper profile, build/report/<profile> for the others, in the
    checkout (``find_root``)."""
    root = find_root(root)
    return root / "build" / "report" if profile == "paper" else root / "build" / "report" / profile


def build(
    profile: str = "paper",
    out: str | Path | None = None,
    *,
    executed: str | Path | None = None,
    readme: str | Path | None = None,
    allow_missing: bool = False,
) -> list[Path]:
    """Write the report of ``profile`` into ``out`` (index.html and one page per executed
    notebook, from ``executed``, by default build/executed/<profile>/). Raises
    FileNotFoundError when a notebook has no executed copy, unless ``allow_missing`` (the
    index then marks it). Returns the files written."""
    root = find_root()
    out = Path(out) if out else default_out(profile, root)
    executed = Path(executed) if executed else root / "build" / "executed" / profile
    text = Path(readme or root / "README.md").read_text()
    sections = notebook_table(text)
    known = {s.notebook for s in sections}
    unlisted = [nb.stem for nb in notebooks(root) if nb.stem not in known]
    if unlisted:
        raise ValueError(f"README.md's notebook table lacks {', '.join(unlisted)}")
    missing = []
    for s in sections:
        path = executed / f"{s.notebook}.ipynb"
        if path.is_file():
            s.executed = path
        else:
            missing.append(str(path))
    if missing and not allow_missing:
        raise FileNotFoundError(
            "no executed notebook " + ", ".join(missing) + f": run make figures PROFILE={profile}"
        )
    revision = commit(root)
    loaded = {}
    for s in sections:
        if s.executed:
            nb = nbformat.read(s.executed, as_version=4)
            s.title = notebook_title(nb, s.notebook)
            s.end_time = str(nb.metadata.get("papermill", {}).get("end_time") or "")
            s.figures, s.tables = prepare_notebook(nb, s.notebook, _figure_folder(nb, profile))
            loaded[s.notebook] = nb
    out.mkdir(parents=True, exist_ok=True)
    pages = {"index.html": render_index(text, sections, profile, revision)}
    for s in sections:
        if s.executed:
            pages[f"{s.notebook}.html"] = render_notebook(
                loaded[s.notebook], s, sections, profile, revision
            )
    for stale in out.glob("*.html"):
        if stale.name not in pages:
            stale.unlink()
    written = []
    for name, page in pages.items():
        path = out / name
        tmp = path.with_name(f".{name}.tmp")
        tmp.write_text(page)
        tmp.replace(path)
        written.append(path)
    return written


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--profile", default="paper")
    parser.add_argument("--out", help="output folder (build/report, build/report/<profile>)")
    parser.add_argument("--executed", help="folder of executed notebooks")
    parser.add_argument(
        "--allow-missing", action="store_true", help="build from the notebooks that exist"
    )
    args = parser.parse_args(argv)
    try:
        written = build(
            args.profile, args.out, executed=args.executed, allow_missing=args.allow_missing
        )
    except (FileNotFoundError, ValueError) as err:
        print(f"report: {err}", file=sys.stderr)
        return 1
    size = sum(p.stat().st_size for p in written)
    print(
        f"report ({args.profile}): {len(written)} pages, {size / 1e6:.1f} MB in {written[0].parent}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())


__all__ = [
    "build",
    "commit",
    "main",
    "notebook_table",
    "results_sections",
    "run_date",
    "sentence",
]
