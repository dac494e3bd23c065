"""The memory a call may take, and the one-line refusal of a call whose arrays would not fit:
checked before anything is allocated (a bottom module: the ensembles and the chaos indicators
both use it)."""

from __future__ import annotations

import os

MEMORY_FALLBACK = 16 * 2**30  # bytes: the memory limit where the machine's cannot be read


def memory_limit() -> int:
    """The most bytes one call's arrays may take: the machine's physical memory
    (MEMORY_FALLBACK where it cannot be read)."""
    try:
        return int(os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (AttributeError, ValueError, OSError):
        return MEMORY_FALLBACK


def check_memory(nbytes: float, cause: str, what: str, remedy: str) -> None:
    """A one-line ValueError, before anything is allocated, when ``what`` would take
    ``nbytes`` (sized by ``cause``, e.g. 'periods = 1000000000') over ``memory_limit()``."""
    limit = memory_limit()
    if nbytes > limit:
        raise ValueError(
            f"{cause} needs {nbytes / 2**30:.1f} GiB for {what}, over the limit of "
            f"{limit / 2**30:.1f} GiB (this machine's memory): {remedy}"
        )
