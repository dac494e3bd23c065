"""The pieces of a notebook's page: the commit and run date, figures and tables as embedded
HTML, the notebook prepared for nbconvert."""

from __future__ import annotations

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
from datetime import datetime
from pathlib import Path

import nbformat

from ..pipeline import figure_dir, find_root
from .readme import _FIGURE_REPR, _WIDGET, FIGURE_SCALE, TABLE_ROWS_SHOWN


def commit(root: Path | None = None) -> str:
    """The commit of ``root`` (the checkout, ``find_root``), with "+ local changes" when its
    tree is not clean."""
    root = find_root(root)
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
        return str(Path(path).resolve().relative_to(find_root()))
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
    inline = set()  # written figures that the notebook displays itself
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
            if has_image:
                inline.update(_written(cell.source, "figure"))
            else:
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
    rest_figures = sorted(
        n[:-4] for n in written if n.endswith(".png") and n[:-4] not in {*figures, *inline}
    )
    rest_tables = sorted(n[:-4] for n in written if n.endswith(".csv") and n[:-4] not in tables)
    if rest_figures or rest_tables:
        extra = nbformat.v4.new_code_cell("# further outputs of this notebook (its manifest)")
        for fig in rest_figures:
            png = (folder / f"{fig}.png").read_bytes()
            extra.outputs.append(_html_output(figure_html(fig, png)))
        for table in rest_tables:
            extra.outputs.append(
                _html_output(table_html(table, (folder / f"{table}.csv").read_text()))
            )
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
