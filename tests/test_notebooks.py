"""Every notebook runs end to end under the quick profile, and writes what it declares."""

import ast
import hashlib
import json
import shutil
from pathlib import Path

import jupytext
import numpy as np
import papermill
import pytest
import yaml
from matplotlib.image import imread

from pullin.notebook import read_table
from pullin.pipeline import ROOT, execute, prepare

NOTEBOOKS = sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.py"))
PROFILES = ("paper", "quick")


def _parameter_names(notebook: Path) -> set[str]:
    """The annotated names of the cell tagged ``parameters``."""
    nb = jupytext.read(notebook)
    (cell,) = [c for c in nb.cells if "parameters" in c.metadata.get("tags", [])]
    tree = ast.parse(cell.source)
    return {node.target.id for node in tree.body if isinstance(node, ast.AnnAssign)}


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
def test_papermill_parses_every_parameter(notebook, tmp_path):
    """papermill reads the parameters cell itself (a comment with '=' defeats its parser)."""
    ipynb = tmp_path / f"{notebook.stem}.ipynb"
    jupytext.write(jupytext.read(notebook), ipynb)
    assert set(papermill.inspect_notebook(str(ipynb))) == _parameter_names(notebook)


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
@pytest.mark.parametrize("profile", PROFILES)
def test_params_files_match_the_parameters_cell(notebook, profile):
    names = _parameter_names(notebook)
    loaded = yaml.safe_load((ROOT / "params" / profile / f"{notebook.stem}.yaml").read_text())
    assert set(loaded) == names - {"params_file", "figure_dir"}
    assert loaded["interactive"] is False  # papermill runs stay headless


def _check_outputs(directory: Path, name: str) -> dict:
    manifest = json.loads((directory / f"{name}.manifest.json").read_text())
    assert manifest["notebook"] == name and manifest["files"]
    for filename, digest in manifest["files"].items():
        path = directory / filename
        data = path.read_bytes()
        assert hashlib.sha256(data).hexdigest() == digest, filename
        if filename.endswith(".png"):
            image = imread(path)[..., :3]
            ink = np.mean(np.any(image < 0.9, axis=-1))
            assert image.std() > 0.05 and ink > 0.02, f"{filename} is (nearly) blank"
        elif filename.endswith(".pdf"):
            assert data.startswith(b"%PDF") and len(data) > 5000, filename
            assert b"CreationDate" not in data and b"Matplotlib v" not in data, filename
        else:
            table = read_table(path)
            assert table and all(len(v) >= 1 for v in table.values()), filename
            for column, values in table.items():
                if isinstance(values, np.ndarray):
                    assert np.isfinite(values).all(), f"{filename}: {column} is not finite"
    return manifest


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_runs_under_the_quick_profile(notebook, tmp_path, monkeypatch):
    monkeypatch.setenv("PULLIN_CACHE_DIR", str(tmp_path / "cache"))  # computed, not reused
    figures = tmp_path / "figures"
    executed = execute(notebook, "quick", figures=figures, executed=tmp_path / "executed")
    assert executed.is_file() and executed.name == f"{notebook.stem}.ipynb"
    manifest = _check_outputs(figures, notebook.stem)
    on_disk = {p.name for p in figures.iterdir()} - {f"{notebook.stem}.manifest.json"}
    assert on_disk == set(manifest["files"]), "undeclared or temporary files left behind"


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
def test_committed_paper_figures_match_their_manifest(notebook):
    """The paper-profile outputs are committed with hashes: they are the files the notebook
    wrote, complete and not trivial."""
    _check_outputs(ROOT / "figures", notebook.stem)


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda d: d.update(omgea=1.3), r"unknown key\(s\) omgea"),
        (lambda d: d.update(periods="many"), r"periods = 'many' must be an integer"),
        (lambda d: d.update(omega=-1.0), r"omega = -1\.0 is out of range \[0\.05, 20\.0\]"),
    ],
)
def test_a_bad_parameter_stops_the_run_naming_key_and_file(tmp_path, edit, message):
    notebook = ROOT / "notebooks" / "01_theorems.py"
    loaded = yaml.safe_load((ROOT / "params" / "quick" / "01_theorems.yaml").read_text())
    edit(loaded)
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(loaded))
    with pytest.raises(papermill.PapermillExecutionError) as info:
        execute(
            notebook,
            "quick",
            figures=tmp_path / "figures",
            executed=tmp_path / "executed",
            params_file=bad,
        )
    assert info.value.ename == "ParameterError"
    assert str(bad) in info.value.evalue
    assert __import__("re").search(message, info.value.evalue)
    # the failed run is kept for inspection, and no executed notebook or figure appears
    assert (tmp_path / "executed" / "01_theorems.failed.ipynb").is_file()
    assert not (tmp_path / "executed" / "01_theorems.ipynb").exists()
    assert not (tmp_path / "figures").exists() or not any((tmp_path / "figures").iterdir())
    shutil.rmtree(tmp_path / "executed")


def test_prepare_injects_overrides_and_writes_the_file_they_came_from(tmp_path):
    """``prepare`` (the browser test's notebook): the quick parameters with ``interactive`` on,
    injected but not run, and a parameter file that says so (the notebook checks the two)."""
    notebook = ROOT / "notebooks" / "03_pss.py"
    target = prepare(notebook, "quick", tmp_path / "03.ipynb", figures=tmp_path, interactive=True)
    nb = json.loads(target.read_text())
    assert nb["metadata"]["kernelspec"]["name"] == "pullin"
    (cell,) = [c for c in nb["cells"] if "injected-parameters" in c["metadata"].get("tags", [])]
    source = "".join(cell["source"])
    assert "interactive = True" in source and str(target.with_suffix(".yaml")) in source
    assert all(not c.get("outputs") for c in nb["cells"] if c["cell_type"] == "code")
    written = yaml.safe_load(target.with_suffix(".yaml").read_text())
    quick = yaml.safe_load((ROOT / "params" / "quick" / "03_pss.yaml").read_text())
    assert written == {**quick, "interactive": True}
    with pytest.raises(ValueError, match=r"overrides \['omega'\] are not parameters"):
        prepare(notebook, "quick", tmp_path / "bad.ipynb", omega=1.0)
