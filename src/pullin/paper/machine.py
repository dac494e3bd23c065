"""The machine a run happens on, in words: the CPU model, its vector extensions and the CPU
numba compiles for. ``make bench`` prints it first, and the pipeline records it in every
executed notebook (the report's run box names it beside the run's duration)."""

from __future__ import annotations

import os
import re
from pathlib import Path

import numba

VECTOR_FLAGS = ("sse4_2", "avx", "avx2", "fma", "avx512f", "avx512dq", "avx512vl")
LLVM_FLAG_NAMES = {"sse4_2": "sse4.2"}  # llvmlite's names, where they differ from the kernel's
AVX2_TARGET = {"NUMBA_CPU_NAME": "haswell", "NUMBA_CPU_FEATURES": ""}  # features: the CPU's own


def machine_facts() -> dict:
    """The CPU model, its logical cores, which of VECTOR_FLAGS it has (/proc/cpuinfo's flags,
    else llvmlite's host features), the CPU that numba compiles for, and the NUMBA_CPU_NAME and
    NUMBA_CPU_FEATURES overrides (None: not set)."""
    import llvmlite.binding as ll

    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        text = ""
    fields = dict(re.findall(r"^(model name|flags)\s*:\s*(.*)$", text, re.M)[::-1])  # first
    if "flags" in fields:
        have, source = set(fields["flags"].split()), "/proc/cpuinfo"
    else:
        features = ll.get_host_cpu_features()
        have = {f for f in VECTOR_FLAGS if features.get(LLVM_FLAG_NAMES.get(f, f), False)}
        source = "llvmlite"
    return {
        "cpu": fields.get("model name") or ll.get_host_cpu_name(),
        "logical_cores": os.cpu_count(),
        "extensions": [f for f in VECTOR_FLAGS if f in have],
        "extensions_from": source,
        "target_cpu": numba.config.CPU_NAME or ll.get_host_cpu_name(),
        "numba_cpu_name": os.environ.get("NUMBA_CPU_NAME"),
        "numba_cpu_features": os.environ.get("NUMBA_CPU_FEATURES"),
    }


def target_label(facts: dict) -> str:
    """The CPU the kernels are compiled for, and whether NUMBA_CPU_NAME chose it."""
    if facts["numba_cpu_name"] is None:
        return f"{facts['target_cpu']} (the host; NUMBA_CPU_NAME not set)"
    features = facts["numba_cpu_features"]
    return f"{facts['target_cpu']} (NUMBA_CPU_NAME set; NUMBA_CPU_FEATURES " + (
        "not set: the host's features)" if features is None else f"= {features!r})"
    )


def machine_line(facts: dict | None = None) -> str:
    """One line: the CPU model, its vector extensions and numba's target."""
    facts = machine_facts() if facts is None else facts
    extensions = ", ".join(facts["extensions"]) or "none of " + " ".join(VECTOR_FLAGS)
    cores, target = facts["logical_cores"], facts["target_cpu"]
    return f"{facts['cpu']} ({cores} cores; {extensions}; numba target {target})"
