"""Which source files a module depends on: the closure of its imports inside the package.

Standard library only, so that ``make`` can run it (``python3 -m`` is not needed: the file is
loaded by path from ``pullin/paper/stamps.py``) before the environment exists. Used by the disk
cache (a result is recomputed when a module it depends on changes, and only then) and by the
Makefile (a notebook reruns when a module it imports changes, and only then)."""

from __future__ import annotations

import ast
import hashlib
from collections.abc import Iterable
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
PACKAGE = PACKAGE_DIR.name  # "pullin"


def module_file(name: str, package_dir: Path = PACKAGE_DIR) -> Path | None:
    """The source file of module ``name`` (pullin.a.b -> a/b.py or a/b/__init__.py), or None."""
    parts = name.split(".")
    if parts[0] != package_dir.name:
        return None
    base = package_dir.joinpath(*parts[1:])
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _module_name(path: Path, package_dir: Path) -> str:
    rel = path.relative_to(package_dir.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def imports(path: Path, package_dir: Path = PACKAGE_DIR) -> set[str]:
    """The package modules that ``path`` imports, anywhere in it (lazy imports included)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    name = _module_name(path, package_dir)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.split(".")[0] == package_dir.name)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                target = ".".join([*base, node.module] if node.module else base)
            else:
                target = node.module or ""
            if target.split(".")[0] != package_dir.name:
                continue
            found.add(target)
            for alias in node.names:  # "from . import bounds" names a submodule
                if module_file(f"{target}.{alias.name}", package_dir):
                    found.add(f"{target}.{alias.name}")
    return found


def closure(
    names: Iterable[str], package_dir: Path = PACKAGE_DIR, *, source: str | None = None
) -> list[Path]:
    """The source files of ``names`` (module names, or source files) and of every package
    module they import, transitively, sorted. ``source``, if given, is code outside the package
    (a notebook's batch cells) whose imports start the closure too."""
    todo = [] if source is None else [module_file(m, package_dir) for m in imports_in(source)]
    for n in names:
        p = Path(n)
        todo.append(p.resolve() if p.suffix == ".py" else module_file(n, package_dir))
    seen: set[Path] = set()
    external: set[Path] = set()
    while todo:
        path = todo.pop()
        if path is None or path in seen or path in external:
            continue
        if package_dir in path.parents:
            seen.add(path)
            found = imports(path, package_dir)
        else:
            external.add(path)
            found = imports_in(path.read_text(), package_dir)
        todo.extend(module_file(m, package_dir) for m in found)
    return sorted(seen) + sorted(external)


def imports_in(source: str, package_dir: Path = PACKAGE_DIR) -> set[str]:
    """Package modules imported (absolutely) by code outside the package."""
    tree = ast.parse(source)
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.split(".")[0] == package_dir.name)
        elif isinstance(node, ast.ImportFrom) and not node.level and node.module:
            if node.module.split(".")[0] == package_dir.name:
                found.add(node.module)
                for alias in node.names:
                    if module_file(f"{node.module}.{alias.name}", package_dir):
                        found.add(f"{node.module}.{alias.name}")
    return found


def digest(paths: Iterable[Path], extra: Iterable[str] = ()) -> str:
    """sha256 over the files' names (relative to the project) and contents, and ``extra``."""
    h = hashlib.sha256()
    root = PACKAGE_DIR.parents[1]
    for path in sorted(Path(p).resolve() for p in paths):
        try:
            label = str(path.relative_to(root))
        except ValueError:
            label = path.name
        h.update(label.encode())
        h.update(b"\0")
        h.update(path.read_bytes())
        h.update(b"\0")
    for item in extra:
        h.update(item.encode())
        h.update(b"\0")
    return h.hexdigest()
