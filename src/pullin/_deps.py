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


def _relative_target(node: ast.ImportFrom, package: str) -> str:
    if not node.level:
        return node.module or ""
    base = package.split(".")
    base = base[: len(base) - (node.level - 1)]
    return ".".join([*base, node.module] if node.module else base)


def provider(module: str, name: str, package_dir: Path = PACKAGE_DIR) -> str:
    """The module that defines ``name`` imported from ``module``: a submodule of that name, or,
    for a package whose __init__ re-exports it, the module it re-exports from (followed until
    the definition), else ``module`` itself."""
    path = module_file(module, package_dir)
    if module_file(f"{module}.{name}", package_dir):
        return f"{module}.{name}"
    if path is None or path.name != "__init__.py":
        return module
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.ImportFrom) and any(
            (a.asname or a.name) == name for a in node.names
        ):
            target = _relative_target(node, module)
            original = next(a.name for a in node.names if (a.asname or a.name) == name)
            return provider(target, original, package_dir)
    return module


def _walk(tree: ast.AST):
    """ast.walk, without the bodies of ``if TYPE_CHECKING:`` (imports for annotations only)."""
    todo = [tree]
    while todo:
        node = todo.pop()
        yield node
        if isinstance(node, ast.If):
            test = node.test
            name = test.id if isinstance(test, ast.Name) else getattr(test, "attr", "")
            if name == "TYPE_CHECKING":
                todo.extend(node.orelse)
                continue
        todo.extend(ast.iter_child_nodes(node))


def _resolve(tree: ast.AST, package: str, package_dir: Path) -> set[str]:
    found: set[str] = set()
    for node in _walk(tree):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.split(".")[0] == package_dir.name)
        elif isinstance(node, ast.ImportFrom):
            target = _relative_target(node, package)
            if target.split(".")[0] != package_dir.name:
                continue
            for alias in node.names:
                found.add(provider(target, alias.name, package_dir))
    return found


def imports(path: Path, package_dir: Path = PACKAGE_DIR) -> set[str]:
    """The package modules that ``path`` imports, anywhere in it (lazy imports included); a
    name imported from a package resolves to the module that defines it (re-exports in an
    ``__init__`` are followed), so an import of ``scan`` depends on the integrator only."""
    tree = ast.parse(path.read_text(), filename=str(path))
    name = _module_name(path, package_dir)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    return _resolve(tree, package, package_dir)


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
    return _resolve(ast.parse(source), package_dir.name, package_dir)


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
