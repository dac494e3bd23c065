"""The disk cache: compute once, exact keys, results rebuilt as the same dataclasses,
invalidation by exactly the modules a result depends on, and entries checked against their
sha256 before use (a bad one is reported, moved aside and recomputed)."""

import logging
import shutil

import numpy as np
import pytest

from pullin import Params, _deps, scan  # _deps (private): the import closure a key hashes
from pullin.cache import (
    cache_key,
    cache_path,
    cached,
    cached_result,
    checksum_path,
    code_version,
    is_cached,
)


def test_cached_computes_once_and_returns_the_stored_arrays(tmp_path):
    calls = []

    def compute():
        calls.append(1)
        return {"a": np.arange(5.0), "b": np.array([True, False])}

    inputs = {"params": Params(0.5, 0.01, 0.3, 1.3), "grid": 5, "xs": np.linspace(0, 1, 3)}
    first = cached("demo", inputs, compute, directory=tmp_path)
    second = cached("demo", inputs, compute, directory=tmp_path)
    assert len(calls) == 1
    for k in first:
        np.testing.assert_array_equal(first[k], second[k])
    entry = cache_path("demo", inputs, tmp_path)
    names = sorted(p.name for p in tmp_path.iterdir())  # the entry and its checksum, no temp files
    assert names == [entry.name, checksum_path(entry).name]
    cached("demo", {**inputs, "grid": 6}, compute, directory=tmp_path)
    assert len(calls) == 2


def test_key_tells_apart_nearby_floats_and_types():
    p = Params(0.5, 0.01, 0.3, 1.3)
    assert cache_key({"p": p}) != cache_key({"p": p.replace(c=1e-300)})
    assert cache_key({"x": 1}) != cache_key({"x": 1.0000000000000002})
    with pytest.raises(TypeError, match="cannot encode"):
        cache_key({"f": object()})


def test_a_result_comes_back_as_the_same_dataclass(tmp_path):
    p = Params(0.5, 0.01, 0.3, 1.3)
    X, V = np.meshgrid(np.linspace(-0.3, 0.3, 5), np.linspace(-0.3, 0.3, 5))
    computed = cached_result("scan", {"p": p}, lambda: scan(p, X, V, 20), directory=tmp_path)
    assert is_cached("scan", {"p": p}, directory=tmp_path)
    stored = cached_result("scan", {"p": p}, lambda: pytest.fail("recomputed"), directory=tmp_path)
    assert type(stored) is type(computed) and stored.params == p and stored.rule == computed.rule
    for name in ("fate", "exit_period", "amplitude", "x", "v"):
        np.testing.assert_array_equal(getattr(stored, name), getattr(computed, name))
    assert stored.bounded_fraction == computed.bounded_fraction


def test_the_key_covers_exactly_the_modules_a_result_depends_on():
    """A scan's entry depends on the integrator, the fates and the model, not on the widgets,
    the basins or the paper's tooling: an edit there keeps it."""
    files = {
        p.relative_to(_deps.PACKAGE_DIR).as_posix() for p in _deps.closure(["pullin.integrate"])
    }
    assert {"integrate/_kernels.py", "integrate/schemes.py", "fates.py", "model.py"} <= files
    assert not any(f.startswith(("widgets/", "paper/", "basins/")) for f in files)
    basins = {p.relative_to(_deps.PACKAGE_DIR).as_posix() for p in _deps.closure(["pullin.basins"])}
    assert {"basins/mapper.py", "basins/capture.py", "integrate/_kernels.py"} <= basins


def test_an_edit_of_a_dependency_invalidates_and_an_edit_elsewhere_does_not(tmp_path, monkeypatch):
    """Edit a copy of the package: a change in fates.py moves the key of a result that depends
    on the integrator; a change in widgets/base.py does not."""
    package = tmp_path / "pullin"
    shutil.copytree(_deps.PACKAGE_DIR, package, ignore=shutil.ignore_patterns("__pycache__"))

    def digest():
        return _deps.digest(_deps.closure(["pullin.integrate"], package), [])

    before = digest()
    (package / "widgets" / "base.py").write_text(
        "# an edit\n" + (package / "widgets" / "base.py").read_text()
    )
    assert digest() == before
    (package / "fates.py").write_text((package / "fates.py").read_text() + "\n# an edit\n")
    assert digest() != before
    assert code_version("pullin.integrate") == code_version(["pullin.integrate"])


def _truncate(path):
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])


def _flip_a_byte(path):
    data = bytearray(path.read_bytes())
    data[len(data) // 3] ^= 0x01
    path.write_bytes(bytes(data))


def _drop_the_checksum(path):
    checksum_path(path).unlink()


@pytest.mark.parametrize("damage", [_truncate, _flip_a_byte, _drop_the_checksum])
def test_a_bad_entry_is_reported_moved_aside_and_recomputed(tmp_path, caplog, damage):
    """A truncated entry, one with a flipped byte (the zip may still open: only the checksum
    tells), or one without its checksum: one log line naming the file, the entry moved to
    <entry>.corrupt, the result recomputed (correct), stored again and then used."""
    calls = []

    def compute():
        calls.append(1)
        return {"a": np.arange(1000.0), "b": np.linspace(0, 1, 7)}

    inputs = {"grid": 5}
    cached("demo", inputs, compute, directory=tmp_path)
    path = cache_path("demo", inputs, tmp_path)
    damage(path)
    with caplog.at_level(logging.WARNING, logger="pullin.cache"):
        again = cached("demo", inputs, compute, directory=tmp_path)
    assert len(calls) == 2
    for k, v in compute().items():
        np.testing.assert_array_equal(again[k], v)
    (record,) = caplog.records
    assert str(path) in record.getMessage() and "\n" not in record.getMessage()
    assert (tmp_path / f"{path.name}.corrupt").is_file()
    assert is_cached("demo", inputs, directory=tmp_path)
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="pullin.cache"):
        cached("demo", inputs, lambda: pytest.fail("recomputed"), directory=tmp_path)
    assert not caplog.records


def test_a_bad_result_entry_is_recomputed_and_the_message_reaches_stderr(tmp_path, capsys):
    """``cached_result`` the same way, with logging not set up (the lastResort handler): the
    one line goes to stderr and names the file."""
    p = Params(0.5, 0.01, 0.3, 1.3)
    X, V = np.meshgrid(np.linspace(-0.3, 0.3, 4), np.linspace(-0.3, 0.3, 4))
    computed = cached_result("scan", {"p": p}, lambda: scan(p, X, V, 5), directory=tmp_path)
    path = cache_path("scan", {"p": p}, tmp_path)
    _truncate(path)
    logger = logging.getLogger("pullin.cache")
    handlers, propagate = logger.handlers[:], logger.propagate
    logger.handlers, logger.propagate = [], False  # as outside pytest: no handler anywhere
    try:
        stored = cached_result("scan", {"p": p}, lambda: scan(p, X, V, 5), directory=tmp_path)
    finally:
        logger.handlers, logger.propagate = handlers, propagate
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(path) in err and "corrupt" in err
    for name in ("fate", "exit_period", "amplitude", "x", "v"):
        np.testing.assert_array_equal(getattr(stored, name), getattr(computed, name))
    assert not is_cached("scan", {"p": p.replace(f=0.2)}, directory=tmp_path)
