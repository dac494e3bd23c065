"""Optional dependencies: importing a module whose extra is missing fails with a message
naming the extra to install."""

from __future__ import annotations

import importlib
from types import ModuleType


def require(extra: str, *modules: str) -> list[ModuleType]:
    """Import ``modules`` or raise ImportError naming the missing one and ``extra``."""
    loaded = []
    for name in modules:
        try:
            loaded.append(importlib.import_module(name))
        except ImportError:
            raise ImportError(
                f"{name} is not installed: it comes with pullin's [{extra}] extra "
                f"(pip install 'pullin[{extra}]')"
            ) from None
    return loaded
