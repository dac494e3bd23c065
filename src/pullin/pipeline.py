"""Execute a jupytext notebook with papermill from its parameter file:

    python -m pullin.pipeline notebooks/01_theorems.py --profile quick

reads params/<profile>/<notebook>.yaml, runs the notebook (cwd notebooks/) into
build/executed/<profile>/<notebook>.ipynb and its figures into figures/ (profile ``paper``) or
build/figures/<profile>/. The executed notebook appears only once the run succeeded (a failed
run is kept as <notebook>.failed.ipynb), so ``make figures`` resumes where it stopped."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import jupytext
import papermill
import yaml

from .notebook import PIPELINE_KEYS

ROOT = Path(__file__).resolve().parents[2]
PROFILES = ("paper", "quick")
KERNEL = "pullin"  # installed into .venv by `make env`


def figure_dir(profile: str, root: Path = ROOT) -> Path:
    """Where a profile's figures and tables go: the committed figures/ for the paper."""
    return root / "figures" if profile == "paper" else root / "build" / "figures" / profile


def _parameters(notebook: Path, profile: str, params_file, figures) -> dict:
    """The profile's parameters for ``notebook``, with the file they came from and the figure
    directory (both parameters of every notebook)."""
    if profile not in PROFILES:
        raise ValueError(f"profile = {profile!r} is unknown: choose one of {PROFILES}")
    name = notebook.stem
    params_file = Path(params_file or ROOT / "params" / profile / f"{name}.yaml").resolve()
    if not params_file.is_file():
        raise FileNotFoundError(f"{params_file}: no parameter file for {name} ({profile})")
    loaded = yaml.safe_load(params_file.read_text()) or {}
    if not isinstance(loaded, dict):
        raise ValueError(f"{params_file}: must be a mapping of parameter names to values")
    figures = Path(figures or figure_dir(profile)).resolve()
    return {**loaded, "params_file": str(params_file), "figure_dir": str(figures)}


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
    unknown = set(overrides) - set(loaded)
    if unknown:
        raise ValueError(f"overrides {sorted(unknown)} are not parameters of {notebook.name}")
    # the notebook checks its injected values against the parameter file: write the file it ran
    target.parent.mkdir(parents=True, exist_ok=True)
    params_file = target.with_suffix(".yaml")
    params_file.write_text(yaml.safe_dump({**loaded, **overrides}, sort_keys=False))
    parameters = {**parameters, **overrides, "params_file": str(params_file)}
    with _as_ipynb(notebook, target.with_name(f".{target.stem}.input.ipynb")) as source:
        papermill.execute_notebook(
            source, str(target), parameters=parameters, kernel_name=KERNEL, prepare_only=True
        )
    return target


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("notebooks", nargs="+", help="notebooks/NN_<section>.py files")
    parser.add_argument("--profile", default="paper", choices=PROFILES)
    args = parser.parse_args(argv)
    for nb in args.notebooks:
        print(f"[{args.profile}] {nb}", flush=True)
        try:
            out = execute(nb, args.profile)
        except papermill.PapermillExecutionError as err:
            print(
                f"{nb} failed in cell {err.exec_count}: {err.ename}: {err.evalue}", file=sys.stderr
            )
            return 1
        except (FileNotFoundError, ValueError) as err:
            print(f"{nb}: {err}", file=sys.stderr)
            return 1
        print(f"  -> {out.relative_to(ROOT)}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
