import numpy as np
import pytest

from pullin import Params
from pullin.cache import cache_key, cached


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
    assert [p.name.startswith("demo-") for p in tmp_path.iterdir()] == [True]  # no temp files
    cached("demo", {**inputs, "grid": 6}, compute, directory=tmp_path)
    assert len(calls) == 2


def test_key_tells_apart_nearby_floats_and_types():
    p = Params(0.5, 0.01, 0.3, 1.3)
    assert cache_key({"p": p}) != cache_key({"p": p.replace(c=1e-300)})
    assert cache_key({"x": 1}) != cache_key({"x": 1.0000000000000002})
    with pytest.raises(TypeError, match="cannot encode"):
        cache_key({"f": object()})
