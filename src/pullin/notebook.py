"""What every notebook does at its top and bottom: check its parameters against the typed
literals of its ``parameters`` cell and the YAML file papermill ran it from, and declare and
write its figures and tables (atomically, with a manifest the tests read)."""

from __future__ import annotations

import csv
import hashlib
import io
import json
import math
import os
import types
import typing
from collections.abc import Mapping
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import yaml

from .plotting import save_figure

# set by the pipeline; the rest of a notebook's parameters come from its YAML file
PIPELINE_KEYS = ("params_file", "figure_dir")


class ParameterError(ValueError):
    """A notebook parameter is unknown, of the wrong type or out of range."""


def _type_name(annotation) -> str:
    return getattr(annotation, "__name__", None) or str(annotation)


def _coerce(key: str, value, annotation, where: str):
    """``value`` as ``annotation`` (float, int, bool, str, list[...]) or ParameterError."""
    origin = typing.get_origin(annotation)
    if origin is list:
        (item,) = typing.get_args(annotation)
        if not isinstance(value, (list, tuple)) or len(value) == 0:
            raise ParameterError(
                f"{where}: {key} = {value!r} must be a non-empty list of {_type_name(item)}"
            )
        return [_coerce(f"{key}[{i}]", v, item, where) for i, v in enumerate(value)]
    if annotation is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParameterError(f"{where}: {key} = {value!r} must be a number (float)")
        if not math.isfinite(value):
            raise ParameterError(f"{where}: {key} = {value!r} must be finite")
        return float(value)
    if annotation is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ParameterError(f"{where}: {key} = {value!r} must be an integer")
        return int(value)
    if annotation is bool:
        if not isinstance(value, bool):
            raise ParameterError(f"{where}: {key} = {value!r} must be true or false")
        return value
    if annotation is str:
        if not isinstance(value, str):
            raise ParameterError(f"{where}: {key} = {value!r} must be a string")
        return value
    raise TypeError(f"parameter {key} has an unsupported annotation {annotation!r}")


def check_parameters(
    namespace: dict,
    ranges: Mapping[str, tuple[float, float]] | None = None,
    intervals: tuple[str, ...] = (),
) -> types.SimpleNamespace:
    """Validate a notebook's parameters, called in the cell after its ``parameters`` cell with
    ``globals()``: every annotated name of that cell is a parameter. The YAML file named by
    ``params_file`` (if any) may only set those names; each value must have its annotation's
    type (an int is accepted for a float) and lie in ``ranges[key] = (low, high)``
    (inclusive; for a list, every item); each key of ``intervals`` must be a pair [low, high]
    with low < high. Raises ParameterError naming the key and the file.
    Returns the checked values as a namespace (floats coerced)."""
    annotations = namespace.get("__annotations__", {})
    ranges = dict(ranges or {})
    for key in (*ranges, *intervals):
        if key not in annotations:
            raise TypeError(f"range given for {key!r}, which is not an annotated parameter")
    params_file = namespace.get("params_file", "")
    where = params_file or "the notebook's parameters cell"
    if params_file:
        try:
            loaded = yaml.safe_load(Path(params_file).read_text()) or {}
        except (OSError, yaml.YAMLError) as err:
            raise ParameterError(f"{params_file}: cannot be read as YAML ({err})") from None
        if not isinstance(loaded, dict):
            raise ParameterError(f"{params_file}: must be a mapping of parameter names to values")
        unknown = sorted(set(loaded) - set(annotations))
        if unknown:
            raise ParameterError(
                f"{params_file}: unknown key(s) {', '.join(unknown)}; "
                f"the parameters are {', '.join(sorted(annotations))}"
            )
        missing = sorted(set(annotations) - set(loaded) - set(PIPELINE_KEYS))
        if missing:
            raise ParameterError(f"{params_file}: missing key(s) {', '.join(missing)}")
        for key, value in loaded.items():
            if namespace.get(key) != value:
                raise ParameterError(
                    f"{params_file}: {key} = {value!r} was not injected (the notebook "
                    f"has {namespace.get(key)!r}): run it through papermill (make figures)"
                )
    checked = {}
    for key, annotation in annotations.items():
        value = _coerce(key, namespace.get(key), annotation, where)
        if key in ranges:
            low, high = ranges[key]
            for item in value if isinstance(value, list) else [value]:
                if not low <= item <= high:
                    raise ParameterError(
                        f"{where}: {key} = {value!r} is out of range [{low}, {high}]"
                    )
        if key in intervals and (len(value) != 2 or not value[0] < value[1]):
            raise ParameterError(f"{where}: {key} = {value!r} must be [low, high] with low < high")
        checked[key] = value
    return types.SimpleNamespace(**checked)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


class Outputs:
    """The figures and tables a notebook declares and writes into ``figure_dir``.

    ``figure(fig, name)`` writes name.png and name.pdf; ``table(name, columns)`` writes
    name.csv; ``finish()`` checks that everything declared was written and writes
    ``<notebook>.manifest.json`` (files and their sha256), which tests/test_notebooks.py reads.
    """

    def __init__(self, figure_dir: str, notebook: str, figures=(), tables=()):
        self.dir = Path(figure_dir)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.notebook = notebook
        self.declared = {f"{n}.{ext}" for n in figures for ext in ("png", "pdf")}
        self.declared |= {f"{n}.csv" for n in tables}
        self.written: list[str] = []

    def _claim(self, filename: str) -> None:
        if filename not in self.declared:
            raise ValueError(f"{self.notebook}: {filename} is written but not declared")
        if filename in self.written:
            raise ValueError(f"{self.notebook}: {filename} is written twice")
        self.written.append(filename)

    def figure(self, fig: plt.Figure, name: str) -> plt.Figure:
        for ext in ("png", "pdf"):
            self._claim(f"{name}.{ext}")
        save_figure(fig, self.dir / name)
        return fig

    def table(self, name: str, columns: Mapping[str, typing.Sequence], fmt: str = ".10g") -> str:
        """Write the columns (equal lengths; numbers formatted with ``fmt``, text as is) to
        name.csv and return the CSV text."""
        self._claim(f"{name}.csv")
        lengths = {len(v) for v in columns.values()}
        if len(lengths) != 1:
            raise ValueError(f"{name}.csv: columns of unequal lengths {sorted(lengths)}")
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(columns)
        for row in zip(*columns.values(), strict=True):
            writer.writerow(
                format(float(v), fmt)
                if isinstance(v, (float, np.floating, int, np.integer)) and not isinstance(v, bool)
                else str(v)
                for v in row
            )
        _write_atomic(self.dir / f"{name}.csv", buffer.getvalue())
        return buffer.getvalue()

    def finish(self) -> dict:
        missing = sorted(self.declared - set(self.written))
        if missing:
            raise RuntimeError(f"{self.notebook}: declared but not written: {', '.join(missing)}")
        files = {
            name: hashlib.sha256((self.dir / name).read_bytes()).hexdigest()
            for name in sorted(self.written)
        }
        manifest = {"notebook": self.notebook, "files": files}
        _write_atomic(
            self.dir / f"{self.notebook}.manifest.json", json.dumps(manifest, indent=1) + "\n"
        )
        return manifest


def _write_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def read_table(path: str | os.PathLike) -> dict[str, np.ndarray | list[str]]:
    """A CSV written by ``Outputs.table``: numeric columns as float arrays, others as lists."""
    with open(path, newline="") as handle:
        rows = list(csv.reader(handle))
    header, body = rows[0], rows[1:]
    columns = {}
    for i, name in enumerate(header):
        values = [row[i] for row in body]
        numeric = all(_is_number(v) for v in values)
        columns[name] = np.array([float(v) for v in values]) if numeric else values
    return columns
