"""Execute a jupytext notebook with papermill from its parameter file:

    python -m pullin.paper.pipeline notebooks/01_theorems.py --profile quick

reads params/<profile>/<notebook>.yaml, runs the notebook (cwd notebooks/) into
build/executed/<profile>/<notebook>.ipynb and its figures into figures/ (profile ``paper``) or
build/figures/<profile>/. The executed notebook appears only once the run succeeded (a failed
run is kept as <notebook>.failed.ipynb), so ``make figures`` resumes where it stopped. Every
cell's wall time (papermill records it) is printed as a table after the run, slowest first.

    python -m pullin.paper.pipeline --reproduce DIR [--profile paper]

reruns every notebook of the profile from scratch (a fresh cache) into DIR and compares each
file with the committed figures/ by sha256, printing those that differ (``make reproduce``).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from .._extras import require

# the extra's message before any import that needs it
jupytext, papermill = require("paper", "jupytext", "papermill")

from .notebook import PIPELINE_KEYS, ParameterError, load_yaml  # noqa: E402

ROOT = Path(__file__).resolve().parents[3]
KERNEL = "pullin"  # installed into .venv by `make env`


def profiles(root: Path = ROOT) -> tuple[str, ...]:
    """The profiles: the folders of params/."""
    return tuple(sorted(p.name for p in (root / "params").iterdir() if p.is_dir()))


def notebooks(root: Path = ROOT) -> list[Path]:
    """notebooks/NN_<section>.py, in order."""
    return sorted((root / "notebooks").glob("[0-9][0-9]_*.py"))


def figure_dir(profile: str, root: Path = ROOT) -> Path:
    """Where a profile's figures and tables go: the committed figures/ for the paper."""
    return root / "figures" if profile == "paper" else root / "build" / "figures" / profile


def _parameters(notebook: Path, profile: str, params_file, figures) -> dict:
    """The profile's parameters for ``notebook``, with the file they came from, the figure
    directory and ``interactive = False`` (the pipeline's keys of every notebook)."""
    if profile not in profiles():
        raise ValueError(f"profile = {profile!r} is unknown: choose one of {profiles()}")
    name = notebook.stem
    params_file = Path(params_file or ROOT / "params" / profile / f"{name}.yaml").resolve()
    if not params_file.is_file():
        raise FileNotFoundError(f"{params_file}: no parameter file for {name} ({profile})")
    loaded = load_yaml(params_file)
    figures = Path(figures or figure_dir(profile)).resolve()
    return {
        **loaded,
        "params_file": str(params_file),
        "figure_dir": str(figures),
        "interactive": False,
    }


@contextmanager
def _as_ipynb(notebook: Path, source: Path) -> Iterator[str]:
    """The jupytext notebook written as the .ipynb ``source`` papermill reads, removed after."""
    jupytext.write(jupytext.read(notebook), source)
    try:
        yield str(source)
    finally:
        source.unlink(missing_ok=True)


def execute(
    notebook: str | os.PathLike,
    profile: str,
    *,
    figures: str | os.PathLike | None = None,
    executed: str | os.PathLike | None = None,
    params_file: str | os.PathLike | None = None,
) -> Path:
    """Run one notebook under ``profile``; returns the executed .ipynb. Raises
    papermill.PapermillExecutionError (with the failing cell's error) when a cell fails."""
    notebook = Path(notebook).resolve()
    parameters = _parameters(notebook, profile, params_file, figures)
    name = notebook.stem
    executed = Path(executed or ROOT / "build" / "executed" / profile).resolve()
    executed.mkdir(parents=True, exist_ok=True)
    target = executed / f"{name}.ipynb"
    partial = executed / f".{name}.running.ipynb"
    try:
        with _as_ipynb(notebook, executed / f".{name}.input.ipynb") as source:
            papermill.execute_notebook(
                source,
                str(partial),
                parameters=parameters,
                kernel_name=KERNEL,
                cwd=str(notebook.parent),
                progress_bar=False,
            )
    except BaseException:
        if partial.exists():
            os.replace(partial, executed / f"{name}.failed.ipynb")
        raise
    os.replace(partial, target)
    (executed / f"{name}.failed.ipynb").unlink(missing_ok=True)
    return target


def cell_times(executed: str | os.PathLike) -> list[tuple[int, float, str]]:
    """(cell number, seconds, first line) of every code cell of an executed notebook, from the
    durations papermill records in each cell's metadata."""
    nb = json.loads(Path(executed).read_text())
    rows = []
    for i, cell in enumerate(nb["cells"]):
        if cell["cell_type"] != "code":
            continue
        seconds = cell.get("metadata", {}).get("papermill", {}).get("duration") or 0.0
        source = "".join(cell["source"]).strip().splitlines()
        rows.append((i, float(seconds), source[0][:60] if source else ""))
    return rows


def timing_table(executed: str | os.PathLike, top: int = 6) -> str:
    """The slowest cells of an executed notebook and its total, as text."""
    rows = cell_times(executed)
    total = sum(r[1] for r in rows)
    lines = [f"  {Path(executed).stem}: {total:.1f} s in {len(rows)} code cells"]
    for i, seconds, first in sorted(rows, key=lambda r: -r[1])[:top]:
        lines.append(f"    cell {i:>3} {seconds:8.1f} s  {first}")
    return "\n".join(lines)


def prepare(
    notebook: str | os.PathLike,
    profile: str,
    target: str | os.PathLike,
    *,
    figures: str | os.PathLike | None = None,
    **overrides,
) -> Path:
    """Write ``notebook`` as ``target`` (.ipynb) with the profile's parameters and
    ``overrides`` (``interactive=True``, say) injected, not run: a notebook to open in
    JupyterLab on the project's kernel. The parameters it was given go to ``target`` .yaml."""
    notebook, target = Path(notebook).resolve(), Path(target).resolve()
    parameters = _parameters(notebook, profile, None, figures)
    loaded = {k: v for k, v in parameters.items() if k not in PIPELINE_KEYS}
    unknown = set(overrides) - set(loaded) - {"interactive"}
    if unknown:
        raise ValueError(f"overrides {sorted(unknown)} are not parameters of {notebook.name}")
    # the notebook checks its injected values against the parameter file: write the file it ran
    target.parent.mkdir(parents=True, exist_ok=True)
    params_file = target.with_suffix(".yaml")
    from_file = {k: v for k, v in overrides.items() if k not in PIPELINE_KEYS}
    import yaml

    params_file.write_text(yaml.safe_dump({**loaded, **from_file}, sort_keys=False))
    parameters = {**parameters, **overrides, "params_file": str(params_file)}
    with _as_ipynb(notebook, target.with_name(f".{target.stem}.input.ipynb")) as source:
        papermill.execute_notebook(
            source, str(target), parameters=parameters, kernel_name=KERNEL, prepare_only=True
        )
    _normalise(target)
    return target


def _normalise(path: Path) -> None:
    """Write a prepared notebook as JupyterLab would save it right after opening it, so that
    opening it does not mark it modified: nbformat 4.5 with cell ids, no papermill metadata,
    and the ``language_info`` of its kernel (JupyterLab adds it from the kernel's first reply
    when it is missing, which marks the notebook modified)."""
    import subprocess

    import nbformat
    from jupyter_client.kernelspec import NoSuchKernel, get_kernel_spec

    nb = nbformat.read(path, as_version=4)
    nbformat.validator.normalize(nb)
    nb.nbformat_minor = max(nb.nbformat_minor, 5)
    for k, cell in enumerate(nb.cells):
        cell.setdefault("id", f"cell-{k}")
        cell.metadata.pop("papermill", None)
    nb.metadata.pop("papermill", None)
    try:
        python = get_kernel_spec(nb.metadata.get("kernelspec", {}).get("name", KERNEL)).argv[0]
    except (NoSuchKernel, IndexError):
        python = None
    info = None
    if python and os.path.realpath(python) == os.path.realpath(sys.executable):
        from ipykernel.ipkernel import IPythonKernel

        info = json.loads(json.dumps(IPythonKernel.language_info))
    elif python:  # the kernel runs another interpreter: ask it
        ask = "import json; from ipykernel.ipkernel import IPythonKernel as K; "
        ask += "print(json.dumps(K.language_info))"
        try:
            done = subprocess.run(
                [python, "-c", ask], capture_output=True, text=True, timeout=60, check=True
            )
            info = json.loads(done.stdout)
        except (OSError, subprocess.SubprocessError, ValueError):
            info = None
    if info:
        nb.metadata["language_info"] = nbformat.from_dict(info)
    nbformat.write(nb, path)


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def reproduce(directory: str | os.PathLike, profile: str = "paper") -> list[str]:
    """Rerun every notebook of ``profile`` from scratch into ``directory`` (figures, executed
    notebooks and a fresh cache there) and compare every file with the committed
    ``figure_dir(profile)``. Returns the files that differ or exist on one side only."""
    directory = Path(directory).resolve()
    figures, executed = directory / "figures", directory / "executed"
    os.environ["PULLIN_CACHE_DIR"] = str(directory / "cache")
    for nb in notebooks():
        print(f"[reproduce {profile}] {nb.name}", flush=True)
        out = execute(nb, profile, figures=figures, executed=executed)
        print(timing_table(out), flush=True)
    committed = figure_dir(profile)
    ours = {p.name for p in figures.iterdir() if p.is_file() and not p.name.startswith(".")}
    theirs = {p.name for p in committed.iterdir() if p.is_file() and not p.name.startswith(".")}
    differ = sorted(
        name
        for name in ours | theirs
        if name not in ours
        or name not in theirs
        or _digest(figures / name) != _digest(committed / name)
    )
    return differ


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("notebooks", nargs="*", help="notebooks/NN_<section>.py files")
    parser.add_argument("--profile", default="paper")
    parser.add_argument("--reproduce", metavar="DIR", help="rerun the profile into DIR, compare")
    args = parser.parse_args(argv)
    if args.profile not in profiles():
        print(f"profile = {args.profile!r} is unknown: choose one of {profiles()}", file=sys.stderr)
        return 2
    if args.reproduce:
        differ = reproduce(args.reproduce, args.profile)
        for name in differ:
            print(f"differs: {name}")
        print(f"{len(differ)} file(s) differ from {figure_dir(args.profile)}")
        return 1 if differ else 0
    for nb in args.notebooks:
        print(f"[{args.profile}] {nb}", flush=True)
        try:
            out = execute(nb, args.profile)
        except papermill.PapermillExecutionError as err:
            print(
                f"{nb} failed in cell {err.exec_count}: {err.ename}: {err.evalue}", file=sys.stderr
            )
            return 1
        except (FileNotFoundError, ValueError, ParameterError) as err:
            print(f"{nb}: {err}", file=sys.stderr)
            return 1
        print(timing_table(out), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
