"""The README is the one source of the report's texts: its sections, tables and notebook
rows, parsed and rendered to HTML."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import mistune

README_TABLE_HEADER = ("notebook", "reproduces", "finding")  # the first columns, in order
RESULTS_HEADING = "Results against the paper"
TABLE_ROWS_SHOWN = 40  # rows of a CSV shown on the page (the download has all)
FIGURE_SCALE = 110 / 150  # figure.dpi / savefig.dpi of pullin.plotting.STYLE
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
