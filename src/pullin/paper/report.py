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
  are left out, progress-bar widgets too.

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
import ast
import base64
import csv
import hashlib
import html
import io
import json
import re
import struct
import subprocess
import sys
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path

import mistune
import nbformat
from jinja2 import DictLoader
from nbconvert import HTMLExporter

from .pipeline import ROOT, figure_dir, notebooks

README_TABLE_HEADER = ("notebook", "reproduces", "finding")  # the first columns, in order
RESULTS_HEADING = "Results against the paper"
TABLE_ROWS_SHOWN = 40  # rows of a CSV shown on the page (the download has all)
FIGURE_SCALE = 110 / 150  # figure.dpi / savefig.dpi of pullin.paper.plotting.STYLE
_WIDGET = "application/vnd.jupyter.widget-view+json"
_FIGURE_REPR = re.compile(r"^<Figure size [0-9.]+x[0-9.]+ with \d+ Axes>$")

# -- README ----------------------------------------------------------------------------------


def readme_sections(text: str) -> tuple[str, list[tuple[str, str]]]:
    """The README split at its ``## `` headings: (the text before the first, [(heading,
    body)]). Lines inside fenced code blocks are never headings."""
    head: list[str] = []
    sections: list[tuple[str, list[str]]] = []
    fenced = False
    for line in text.splitlines():
        if line.startswith("```"):
            fenced = not fenced
        if not fenced and line.startswith("## "):
            sections.append((line[3:].strip(), []))
        elif sections:
            sections[-1][1].append(line)
        else:
            head.append(line)
    return "\n".join(head), [(h, "\n".join(body).strip("\n")) for h, body in sections]


def _split_row(line: str) -> list[str]:
    """The cells of a markdown table row; a | inside a code span or escaped does not split."""
    cells, cell, code = [], [], False
    body = line.strip()
    body = body[1:] if body.startswith("|") else body
    body = body[:-1] if body.endswith("|") and not body.endswith("\\|") else body
    i = 0
    while i < len(body):
        ch = body[i]
        if ch == "\\" and i + 1 < len(body) and body[i + 1] == "|":
            cell.append("|")
            i += 2
            continue
        if ch == "`":
            code = not code
        if ch == "|" and not code:
            cells.append("".join(cell).strip())
            cell = []
        else:
            cell.append(ch)
        i += 1
    cells.append("".join(cell).strip())
    return cells


def markdown_tables(text: str) -> list[tuple[list[str], list[list[str]]]]:
    """Every pipe table of a markdown text: (header cells, rows of cells)."""
    tables, block = [], []
    for line in [*text.splitlines(), ""]:
        if line.lstrip().startswith("|"):
            block.append(line)
            continue
        if len(block) >= 2 and re.fullmatch(r"[\s|:\-]+", block[1]):
            tables.append((_split_row(block[0]), [_split_row(r) for r in block[2:]]))
        block = []
    return tables


def _plain(cell: str) -> str:
    return cell.replace("`", "").strip()


@dataclass
class Section:
    """One notebook as the README describes it (its row of the notebook table)."""

    notebook: str
    reproduces: str  # markdown
    finding: str  # markdown
    outputs: str = ""  # markdown
    executed: Path | None = None
    title: str = ""
    end_time: str = ""
    figures: list[str] = field(default_factory=list)  # the anchors its page has
    tables: list[str] = field(default_factory=list)


def notebook_table(readme: str) -> list[Section]:
    """The README's table ``| notebook | reproduces | finding | outputs ... |``, one Section
    per row. Raises ValueError when the README has no such table."""
    for header, rows in markdown_tables(readme):
        names = [_plain(h).lower() for h in header]
        if tuple(names[: len(README_TABLE_HEADER)]) == README_TABLE_HEADER:
            outputs = next((i for i, n in enumerate(names) if n.startswith("outputs")), None)
            return [
                Section(
                    notebook=_plain(r[0]),
                    reproduces=r[1],
                    finding=r[2],
                    outputs=r[outputs] if outputs is not None and outputs < len(r) else "",
                )
                for r in rows
            ]
    raise ValueError(
        "README.md has no notebook table with the columns "
        + " | ".join(README_TABLE_HEADER)
        + " (the report reads each notebook's finding from it)"
    )


def results_sections(readme: str) -> list[tuple[str, str]]:
    """The README's ``## Results against the paper ...`` sections: (heading, markdown)."""
    found = [(h, body) for h, body in readme_sections(readme)[1] if h.startswith(RESULTS_HEADING)]
    if not found:
        raise ValueError(f'README.md has no "## {RESULTS_HEADING} ..." section')
    return found


def readme_intro(readme: str) -> tuple[str, str]:
    """The README's title (its ``# `` line) and the paragraphs before the first ``## ``."""
    head = readme_sections(readme)[0].strip().splitlines()
    title = head[0][2:].strip() if head and head[0].startswith("# ") else "pullin"
    return title, "\n".join(head[1:]).strip()


_MARKDOWN = mistune.create_markdown(escape=True, plugins=["table"])


def markdown(text: str) -> str:
    return _MARKDOWN(text)


def markdown_inline(text: str) -> str:
    """One table cell's markdown as inline HTML (without the paragraph around it)."""
    out = markdown(text).strip()
    return out[3:-4] if out.startswith("<p>") and out.endswith("</p>") else out


def sentence(text: str) -> str:
    """A table cell's markdown as a sentence: capital first letter, full stop."""
    text = text.strip()
    text = text[:1].upper() + text[1:]
    return text if text.endswith((".", "!", "?")) else text + "."


# -- provenance ------------------------------------------------------------------------------


def commit(root: Path = ROOT) -> str:
    """The commit of ``root``, with "+ local changes" when its tree is not clean."""
    try:
        head = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True
        )
        status = subprocess.run(
            ["git", "-C", str(root), "status", "--porcelain"], capture_output=True, text=True
        )
    except OSError:
        return "unknown (git is not installed)"
    if head.returncode or status.returncode:
        return "unknown (not a git checkout)"
    return head.stdout.strip() + (" + local changes" if status.stdout.strip() else "")


def run_date(end_time: str) -> str:
    """papermill's ISO end_time as ``YYYY-MM-DD HH:MM UTC``."""
    try:
        when = datetime.fromisoformat(end_time)
    except (TypeError, ValueError):
        return "unknown"
    return when.strftime("%Y-%m-%d %H:%M UTC") if when.utcoffset() is not None else str(when)


def _relative(path: str) -> str:
    try:
        return str(Path(path).resolve().relative_to(ROOT))
    except (ValueError, OSError):
        return path


# -- one notebook ----------------------------------------------------------------------------


def _written(source: str, kind: str) -> list[str]:
    """The names a code cell writes through ``<outputs>.figure(fig, "name")`` or
    ``<outputs>.table("name", ...)`` (string literals only)."""
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return []
    names = []
    for node in ast.walk(tree):
        if not (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute)
            and node.func.attr == kind
        ):
            continue
        position = 1 if kind == "figure" else 0
        args = [*node.args[position : position + 1], *(k.value for k in node.keywords)]
        for arg in args:
            if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
                names.append(arg.value)
                break
    return sorted(set(names), key=names.index)


def _png_width(data: bytes) -> int:
    return struct.unpack(">I", data[16:20])[0] if data[:8] == b"\x89PNG\r\n\x1a\n" else 0


def figure_html(name: str, data: bytes) -> str:
    width = round(_png_width(data) * FIGURE_SCALE)
    size = f' width="{width}"' if width else ""
    encoded = base64.b64encode(data).decode()
    return (
        f'<figure class="pullin-figure" id="fig-{html.escape(name)}">'
        f'<img src="data:image/png;base64,{encoded}" alt="{html.escape(name)}"{size}>'
        f"<figcaption>{html.escape(name)}.png</figcaption></figure>"
    )


def table_html(name: str, text: str) -> str:
    rows = list(csv.reader(io.StringIO(text)))
    header, body = (rows[0], rows[1:]) if rows else ([], [])
    shown = body[:TABLE_ROWS_SHOWN]
    cells = "".join(
        "<tr>" + "".join(f"<td>{html.escape(v)}</td>" for v in row) + "</tr>" for row in shown
    )
    more = (
        f'<p class="note">the first {len(shown)} of {len(body)} rows; the download has all</p>'
        if len(body) > len(shown)
        else ""
    )
    download = base64.b64encode(text.encode()).decode()
    opened = " open" if len(body) <= 12 else ""
    return (
        f'<details class="pullin-table" id="table-{html.escape(name)}"{opened}>'
        f"<summary>table {html.escape(name)}.csv: {len(body)} rows, {len(header)} columns"
        "</summary>"
        '<div class="scroll"><table><thead><tr>'
        + "".join(f"<th>{html.escape(h)}</th>" for h in header)
        + f"</tr></thead><tbody>{cells}</tbody></table></div>{more}"
        f'<p class="note"><a download="{html.escape(name)}.csv" '
        f'href="data:text/csv;base64,{download}">download {html.escape(name)}.csv</a></p>'
        "</details>"
    )


def _html_output(markup: str) -> nbformat.NotebookNode:
    return nbformat.v4.new_output("display_data", data={"text/html": markup})


def _figure_folder(nb, profile: str) -> Path:
    """Where the notebook wrote its figures: its figure_dir parameter, or the profile's."""
    given = nb.metadata.get("papermill", {}).get("parameters", {}).get("figure_dir")
    if given and Path(given).is_dir():
        return Path(given)
    return figure_dir(profile)


def _manifest(folder: Path, name: str) -> set[str]:
    """The files of ``folder`` that the notebook's manifest lists, as they are there now; one
    that is missing or whose sha256 differs from the manifest's is left out, with a warning
    (it did not come from the run the manifest records)."""
    path = folder / f"{name}.manifest.json"
    if not path.is_file():
        print(f"report: {name}: no manifest {path}: its figures are not shown", file=sys.stderr)
        return set()
    found = set()
    for filename, digest in json.loads(path.read_text())["files"].items():
        file = folder / filename
        if not file.is_file():
            print(f"report: {name}: {file} is in its manifest but missing", file=sys.stderr)
        elif hashlib.sha256(file.read_bytes()).hexdigest() != digest:
            print(f"report: {name}: {file} differs from its manifest: left out", file=sys.stderr)
        else:
            found.add(filename)
    return found


def prepare_notebook(nb, name: str, folder: Path) -> tuple[list[str], list[str]]:
    """Shape an executed notebook for reading, in place: drop the default-parameters cell,
    the explorer cell and the markdown that introduces it, widget outputs (progress bars) and
    the text repr of figures; after each cell, the figures and tables it wrote, from
    ``folder``. Returns the figure and table names placed, in order."""
    written = _manifest(folder, name)
    cells, figures, tables = [], [], []
    for cell in nb.cells:
        tags = cell.metadata.get("tags", [])
        if "parameters" in tags or "explorer" in tags:
            if "explorer" in tags and cells and cells[-1].cell_type == "markdown":
                if cells[-1].source.lstrip("# ").lower().startswith("explore"):
                    cells.pop()
            continue
        if cell.cell_type == "code":
            outputs = []
            has_image = False
            for out in cell.outputs:
                data = out.get("data", {})
                if _WIDGET in data:
                    continue
                if out.output_type == "execute_result" and _FIGURE_REPR.match(
                    str(data.get("text/plain", "")).strip()
                ):
                    continue
                has_image |= any(k.startswith("image/") for k in data)
                outputs.append(out)
            if not has_image:
                for fig in _written(cell.source, "figure"):
                    if f"{fig}.png" in written and fig not in figures:
                        png = (folder / f"{fig}.png").read_bytes()
                        outputs.append(_html_output(figure_html(fig, png)))
                        figures.append(fig)
            for table in _written(cell.source, "table"):
                if f"{table}.csv" in written and table not in tables:
                    text = (folder / f"{table}.csv").read_text()
                    outputs.append(_html_output(table_html(table, text)))
                    tables.append(table)
            cell.outputs = outputs
        cells.append(cell)
    # anything the manifest lists that no cell claimed by a literal name goes at the end
    rest_figures = sorted(n[:-4] for n in written if n.endswith(".png") and n[:-4] not in figures)
    rest_tables = sorted(n[:-4] for n in written if n.endswith(".csv") and n[:-4] not in tables)
    if rest_figures or rest_tables:
        extra = nbformat.v4.new_code_cell("# further outputs of this notebook (its manifest)")
        for fig in rest_figures:
            png = (folder / f"{fig}.png").read_bytes()
            extra.outputs.append(_html_output(figure_html(fig, png)))
        for table in rest_tables:
            extra.outputs.append(_html_output(table_html(table, (folder / f"{table}.csv").read_text())))
        cells.append(extra)
        figures += rest_figures
        tables += rest_tables
    nb.cells = cells
    nb.metadata.pop("widgets", None)
    return figures, tables


def notebook_title(nb, default: str) -> str:
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            found = re.search(r"^# (.+)$", cell.source, flags=re.M)
            if found:
                return found.group(1).strip()
    return default


CSS = """
:root { --fg: #1d1d1f; --muted: #5b616b; --line: #d8dce3; --bg-code: #f6f8fa; --link: #1f5fbf; }
* { box-sizing: border-box; }
body { margin: 0; color: var(--fg); background: #fff; line-height: 1.5;
  font: 16px/1.55 -apple-system, "Segoe UI", Roboto, "DejaVu Sans", Helvetica, Arial, sans-serif; }
a { color: var(--link); }
nav.top { position: sticky; top: 0; z-index: 2; background: #f9fafb; border-bottom: 1px solid var(--line);
  padding: .45rem 1rem; font-size: .9rem; display: flex; gap: 1.2rem; flex-wrap: wrap; align-items: center; }
nav.top .spacer { flex: 1; }
nav.top button { font: inherit; font-size: .85rem; padding: .15rem .6rem; cursor: pointer; }
main { max-width: 1180px; margin: 0 auto; padding: 1rem 1.25rem 3rem; }
header.run { color: var(--muted); font-size: .9rem; border-left: 3px solid var(--line);
  padding: .2rem .8rem; margin: 1rem 0 1.5rem; }
header.run code { font-size: .85rem; }
footer { max-width: 1180px; margin: 0 auto; padding: 1rem 1.25rem 2rem; color: var(--muted);
  font-size: .85rem; border-top: 1px solid var(--line); }
h1 { font-size: 1.6rem; line-height: 1.25; } h2 { font-size: 1.3rem; margin-top: 2.2rem; }
h3 { font-size: 1.08rem; }
code, pre { font-family: "DejaVu Sans Mono", Menlo, Consolas, monospace; font-size: .86rem; }
pre { background: var(--bg-code); padding: .6rem .8rem; overflow-x: auto; border-radius: 4px; }
table { border-collapse: collapse; margin: .8rem 0; font-size: .9rem; }
th, td { border: 1px solid var(--line); padding: .3rem .55rem; vertical-align: top; text-align: left; }
th { background: #f3f5f8; }
.scroll { overflow-x: auto; max-height: 28rem; overflow-y: auto; }
.pullin-table table { font-size: .8rem; } .pullin-table td { white-space: nowrap; }
.note { color: var(--muted); font-size: .85rem; margin: .3rem 0; }
figure.pullin-figure { margin: 1rem 0; }
figure.pullin-figure img, .jp-RenderedImage img { max-width: 100%; height: auto; }
figcaption { color: var(--muted); font-size: .8rem; }
.jp-Cell { margin: .4rem 0; }
.jp-OutputArea-output pre { background: #fbfbfc; border-left: 3px solid var(--line); border-radius: 0; }
.jp-OutputArea-output[data-mime-type="application/vnd.jupyter.stderr"] pre { background: #fff5f5; }
details.code > summary, details.pullin-table > summary { cursor: pointer; color: var(--muted);
  font-size: .82rem; user-select: none; }
details.code { margin: .2rem 0; }
details.code .highlight pre { margin: .3rem 0; }
.sections { list-style: none; padding: 0; }
.sections li { border: 1px solid var(--line); border-radius: 6px; padding: .7rem 1rem; margin: .8rem 0; }
.sections h3 { margin: 0 0 .3rem; }
.sections .finding { margin: .2rem 0; font-weight: 500; }
.sections .reproduces, .sections .outputs { margin: .2rem 0; color: var(--muted); font-size: .9rem; }
.missing { color: #a33; }
a.anchor-link { visibility: hidden; text-decoration: none; margin-left: .3em; color: var(--muted); }
h1:hover > a.anchor-link, h2:hover > a.anchor-link, h3:hover > a.anchor-link { visibility: visible; }
"""

TOGGLE_JS = """
(function () {
  var button = document.getElementById("toggle-code");
  if (!button) { return; }
  button.addEventListener("click", function () {
    var blocks = document.querySelectorAll("details.code");
    var open = button.getAttribute("aria-pressed") !== "true";
    for (var i = 0; i < blocks.length; i++) { blocks[i].open = open; }
    button.setAttribute("aria-pressed", open ? "true" : "false");
    button.textContent = open ? "hide code" : "show code";
  });
})();
"""

PAGE_TEMPLATE = """{%- extends 'base.html.j2' -%}
{%- block header -%}
<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{{ resources.pullin.title | e }}</title>
{% for css in resources.inlining.css -%}
<style>{{ css }}</style>
{% endfor -%}
<style>{{ resources.pullin.css }}</style>
</head>
{%- endblock header -%}
{%- block body_header -%}
<body>
{{ resources.pullin.nav }}
<main>
{{ resources.pullin.run }}
{%- endblock body_header -%}
{% block input_group -%}
<details class="code">
<summary>{{ 'parameters of this run (papermill)' if 'injected-parameters' in cell.metadata.get('tags', []) else 'code' }}</summary>
{{ super() }}
</details>
{%- endblock input_group %}
{% block body_footer %}
</main>
{{ resources.pullin.footer }}
<script>{{ resources.pullin.js }}</script>
</body>
{% endblock body_footer %}
{% block footer %}
</html>
{% endblock footer %}
"""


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
        links.append('<button id="toggle-code" type="button" aria-pressed="false">show code</button>')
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
        f"<h2 id=\"results-{i}\">{html.escape(heading)}</h2>\n{markdown(body)}"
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
        f'<nav class="top"><a href="index.html">index</a> <a href="#sections">sections</a> {toc}</nav>\n'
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


def default_out(profile: str, root: Path = ROOT) -> Path:
    """build/report for the paper profile, build/report/<profile> for the others."""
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
    out = Path(out) if out else default_out(profile)
    executed = Path(executed) if executed else ROOT / "build" / "executed" / profile
    text = Path(readme or ROOT / "README.md").read_text()
    sections = notebook_table(text)
    known = {s.notebook for s in sections}
    unlisted = [nb.stem for nb in notebooks() if nb.stem not in known]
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
    revision = commit()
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
    print(f"report ({args.profile}): {len(written)} pages, {size / 1e6:.1f} MB in {written[0].parent}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
