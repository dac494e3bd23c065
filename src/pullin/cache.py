"""A disk cache for heavy results (paper-scale scans): arrays stored as
``<directory>/<name>-<key>.npz`` with key = sha256 of the inputs (as JSON) and of the package's
source code, so a change of either recomputes. Written to a temporary file and renamed, so an
interrupted run leaves no half-written entry and a rerun is instant."""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
import os
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np

PACKAGE = Path(__file__).resolve().parent
DEFAULT_DIRECTORY = PACKAGE.parents[1] / "build" / "cache"


@functools.lru_cache(maxsize=1)
def code_version() -> str:
    """sha256 of every module of the package (any edit invalidates every entry)."""
    digest = hashlib.sha256()
    for path in sorted(PACKAGE.glob("*.py")):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def _jsonable(value):
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {"__type__": type(value).__name__, **_jsonable(dataclasses.asdict(value))}
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in sorted(value.items())}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return {
            "__array__": hashlib.sha256(np.ascontiguousarray(value).tobytes()).hexdigest(),
            "shape": list(value.shape),
            "dtype": str(value.dtype),
        }
    if isinstance(value, (np.integer, np.floating)):
        return value.item()
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    raise TypeError(f"cache key: cannot encode {type(value).__name__} {value!r}")


def cache_key(inputs: Mapping) -> str:
    """sha256 of the inputs (JSON, floats exact via repr) and of the code version."""
    text = json.dumps(_jsonable(inputs), sort_keys=True, allow_nan=True)
    return hashlib.sha256((text + code_version()).encode()).hexdigest()[:24]


def cache_directory() -> Path:
    """``$PULLIN_CACHE_DIR`` if set, else build/cache in the project."""
    return Path(os.environ.get("PULLIN_CACHE_DIR", DEFAULT_DIRECTORY))


def cache_path(name: str, inputs: Mapping, directory: str | os.PathLike | None = None) -> Path:
    """Where ``cached`` stores (or finds) the entry for these inputs."""
    if not name or "/" in name:
        raise ValueError(f"name = {name!r} must be a non-empty file name")
    folder = Path(directory) if directory else cache_directory()
    return folder / f"{name}-{cache_key(inputs)}.npz"


def cached(
    name: str,
    inputs: Mapping,
    compute: Callable[[], Mapping[str, np.ndarray]],
    *,
    directory: str | os.PathLike | None = None,
) -> dict[str, np.ndarray]:
    """``compute()`` (a dict of arrays) the first time, the stored arrays afterwards."""
    path = cache_path(name, inputs, directory)
    folder = path.parent
    if path.is_file():
        with np.load(path) as stored:
            return {k: stored[k] for k in stored.files}
    result = {k: np.asarray(v) for k, v in compute().items()}
    folder.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(tmp, "wb") as handle:
        np.savez(handle, **result)
    os.replace(tmp, path)
    return result
