"""backend="cuda" (pullin.integrate._cuda) in numba's CUDA simulator: the GPU kernel's fates,
exit periods, states and amplitudes equal the CPU kernel's; the same errors for bad input; the
basin mapper's labels equal; one clear error without a GPU; the GPU build's rounded
operations (libdevice dadd_rn, dmul_rn, ddiv_rn as IEEE +, *, /) compiled on the CPU and in
the simulator, against the CPU kernel; and, where the CUDA toolkit is installed, PTX without
fused multiply-adds.

Not checked here: NVVM's compile of the kernels (the PTX test, skipped without the CUDA
toolkit wheels of pullin's gpu extra, which the lock leaves out); and, on a GPU only, that the
compiled intrinsics round as IEEE operations, and a device run bit for bit.

The simulator is chosen when numba.cuda is first imported, from NUMBA_ENABLE_CUDASIM, so each
check runs in a fresh interpreter (tests/cuda_sim.py) with warnings as errors, as here."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pullin import Params, scan

HELPER = Path(__file__).with_name("cuda_sim.py")
SKIP = 77  # cuda_sim.SKIP


def run_check(name: str, *, simulator: bool = True, timeout: float = 300) -> str:
    env = dict(os.environ)
    env.pop("NUMBA_ENABLE_CUDASIM", None)
    if simulator:
        env["NUMBA_ENABLE_CUDASIM"] = "1"
    proc = subprocess.run(
        [sys.executable, "-W", "error", str(HELPER), name],
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    if proc.returncode == SKIP:
        pytest.skip(proc.stdout.strip().splitlines()[-1])
    assert proc.returncode == 0, f"{name} failed:\n{proc.stdout}\n{proc.stderr}"
    assert proc.stdout.strip().endswith("ok") and not proc.stderr, proc.stdout + proc.stderr
    return proc.stdout


@pytest.mark.parametrize("case", ["scan_c0", "scan_damped"])
def test_gpu_kernel_equals_the_cpu_kernel(case):
    """6 x 6 starts over Fig. 3's domain, 20 periods, c = 0 and 1e-3: fates and exit periods
    identical, states and amplitudes to 1e-12 (bit for bit in fact), in one call and in chunks."""
    out = run_check(case)
    assert "bitwise True" in out


def test_every_scheme_and_table_placement():
    """All schemes (2 to 11 stages), tables in shared or global memory, small blocks, and the
    device functions compiled as such: all equal to the CPU kernel bit for bit."""
    run_check("variants")


def test_device_functions_are_the_cpu_formulas():
    """force and fate_code rebuilt from their own source, every + - * / an explicitly rounded
    operation: the CPU's doubles, bit for bit."""
    run_check("device_functions")


def test_bad_input_gives_the_same_errors():
    run_check("bad_input")


def test_basin_mapper_on_the_gpu_labels_as_on_the_cpu():
    """AttractorMapper(backend="cuda"): starts captured by the T and the 3T orbit, pull-ins and
    unsettled ones, labelled as on the CPU, with the same settle periods and states."""
    run_check("mapper")


def test_without_a_gpu_one_clear_error():
    """No GPU, no simulator: scan and the mapper raise one CudaUnavailable that says so and how
    to go on; a CPU scan never imports numba.cuda."""
    run_check("no_gpu", simulator=False)


def test_the_gpu_arithmetic_compiled_on_the_cpu_is_the_cpu_kernel():
    """The rounded operations the GPU build uses, which the simulator's plain-Python build
    never runs: ``_rounded_ops`` with libdevice's dadd_rn, dmul_rn, ddiv_rn mapped to IEEE
    +, *, /, the device functions rebuilt on them and ``build``'s per-thread ``run``, all
    compiled by numba.njit on the CPU: 64 starts of Fig. 3's domain over 50 periods (N = 128,
    c = 0) equal the CPU kernel bit for bit, and a multiply one ulp off does not."""
    run_check("rounded_source", simulator=False)


def test_the_gpu_build_in_the_simulator_is_the_cpu_kernel():
    """``build`` as for a GPU (device functions cuda.jit(device=True), ``_rounded_ops``) in the
    simulator, tables in shared and in global memory: the CPU kernel, bit for bit."""
    run_check("rounded_kernels")


def test_ptx_has_no_fused_multiply_add():
    """Needs the CUDA toolkit wheels (pullin's gpu extra): skipped without them."""
    run_check("ptx", simulator=False)


@pytest.mark.parametrize("backend", ["gpu", "CUDA", "", None])
def test_an_unknown_backend_is_refused(backend):
    p = Params(alpha=0.5, Vd=0.01, f=0.3, omega=1.3)
    with pytest.raises(ValueError, match=r"backend = .* is unknown: choose one of \['cpu'"):
        scan(p, np.array([0.1]), np.array([0.0]), 2, backend=backend)
