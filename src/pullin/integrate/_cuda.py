"""The ensemble kernel on an NVIDIA GPU (numba-cuda): ``scan``, ``run_ensemble`` and the basin
mapper with ``backend="cuda"``.

One thread integrates one start with the tables and fate rules of the CPU kernel
(``_kernels.period_of_tile``): the same kicks and drifts in the same order, the fates of
``pullin.fates.fate_code`` at every step end, the amplitude max |min(x, 1)| and the step of a
label. A thread whose trajectory is labelled stops at once (its section state stays the last
one before its fate, as on the CPU). The kick and drift tables are copied into the block's
shared memory (dynamic shared memory, 16 (N s + s) bytes: 12 KiB for N = 128 and 6 stages);
tables above ``SHARED_BYTES`` are read from global memory instead (every thread of a warp reads
the same entry at the same time, so the reads are broadcasts either way).

**The same arithmetic.** Device code cannot call the CPU's njit functions, so ``force`` and
``fate_code`` are compiled for the GPU from their own Python source (``device_source``): the
formula is written once. NVVM, CUDA's compiler, fuses a * b + c into one fused multiply-add by
default (a different rounding; numba-cuda has no switch for it), and the CPU does not; so every
+, -, * and / of those functions and of the kernel's steps is an explicitly rounded libdevice
operation (``dadd_rn``, ``dmul_rn``, ``ddiv_rn``), which NVVM never fuses (min, max and abs
are exact). Each operation then rounds as on the CPU (whose kernel has no fused multiply-adds
either), so a GPU trajectory should be the CPU's bit for bit, the chaotic layer's included.
tests/test_cuda.py checks the kernel against the CPU in numba's CUDA simulator (bit for bit)
and, where the CUDA toolkit is installed, that the compiled PTX holds no fma; not yet on a GPU.

``numba.cuda`` is imported only by this module, which ``ensemble`` imports only for
``backend="cuda"``. Without a GPU, ``NUMBA_ENABLE_CUDASIM=1`` (set before Python starts) runs
the kernel in numba's CUDA simulator: slow (Python threads), for tests.
"""

from __future__ import annotations

import ast
import functools
import importlib.util
import inspect
import textwrap
from collections.abc import Callable

import numpy as np
from numba import float64

from ..errors import CudaUnavailable
from ..fates import fate_code
from ..model import force
from ._kernels import TILE

try:  # the simulator finds the kernels' ``cuda`` among their globals: a module-level import
    from numba import cuda
except ImportError as err:  # numba without its CUDA target (numba-cuda or the built-in one)
    cuda = None
    _IMPORT_ERROR: ImportError | None = err
else:
    _IMPORT_ERROR = None

# dynamic shared memory a block may use without opting in (all GPUs numba-cuda supports)
SHARED_BYTES = 48 * 1024
# the kernels' argument types: x, v, amp, fate, when; n_periods, period0, steps; par and tables
SIGNATURE = (
    "void({0}, {0}, {0}, int8[::1], int64[::1], int64, int64, int64, {0}, {0}, {0}, {0}, {0})"
)
SIGNATURE = SIGNATURE.format("float64[::1]")

NO_GPU = (
    "backend='cuda' needs an NVIDIA GPU with a CUDA driver: none was found "
    "(numba.cuda.is_available() is False); use backend='cpu' or set NUMBA_ENABLE_CUDASIM=1 "
    "(before Python starts) to run the CUDA simulator"
)
NO_NUMBA_CUDA = (
    "backend='cuda' needs the numba-cuda package ({why}): install pullin's gpu extra, "
    "pip install '.[gpu]' (numba-cuda with the CUDA 12 toolkit wheels), or use backend='cpu'"
)

NO_RECORD = (
    "record (every section state, as section_orbits asks) is not supported on backend='cuda': "
    "use backend='cpu'"
)


def simulated() -> bool:
    """Whether numba.cuda is numba's CUDA simulator (NUMBA_ENABLE_CUDASIM=1)."""
    require()
    from numba.cuda.core import config

    return bool(config.ENABLE_CUDASIM)


def require() -> None:
    """Raise ``CudaUnavailable`` (one message saying what is missing) unless numba-cuda is
    installed and a GPU, or the simulator, is there."""
    if importlib.util.find_spec("numba_cuda") is None:
        raise CudaUnavailable(NO_NUMBA_CUDA.format(why="it is not installed"))
    if cuda is None or getattr(cuda, "implementation", None) != "NVIDIA":
        why = f"import failed: {_IMPORT_ERROR}" if cuda is None else "numba's own is loaded"
        raise CudaUnavailable(NO_NUMBA_CUDA.format(why=why))
    if not cuda.is_available():
        raise CudaUnavailable(NO_GPU)


# ---------------------------------------------------------------- one source for CPU and GPU

_ROUNDED = {ast.Add: "_add", ast.Sub: "_sub", ast.Mult: "_mul", ast.Div: "_div"}
_REFUSED = (ast.Pow, ast.Mod, ast.FloorDiv, ast.MatMult)


class _RoundEach(ast.NodeTransformer):
    """a + b -> _add(a, b), and so on for - * /: one explicitly rounded operation each, in the
    order Python evaluates them."""

    def visit_BinOp(self, node: ast.BinOp) -> ast.AST:
        self.generic_visit(node)
        if isinstance(node.op, _REFUSED):
            raise ValueError(f"device_source: no rounded form of {type(node.op).__name__}")
        name = _ROUNDED.get(type(node.op))
        if name is None:  # & | ^ on the booleans of fate_code
            return node
        call = ast.Call(ast.Name(name, ast.Load()), [node.left, node.right], [])
        return ast.copy_location(call, node)

    def visit_AugAssign(self, node: ast.AugAssign) -> ast.AST:
        raise ValueError("device_source: write x = x + y, not x += y")


def device_source(func: Callable) -> str:
    """The source of the njit function ``func`` without its decorators and with every +, -, *
    and / as a call of _add, _sub, _mul, _div (same operands, same order)."""
    tree = ast.parse(textwrap.dedent(inspect.getsource(func.py_func)))
    tree.body[0].decorator_list = []
    tree = ast.fix_missing_locations(_RoundEach().visit(tree))
    return ast.unparse(tree)


def _plain_ops() -> dict:
    def _add(a, b):
        return a + b

    def _sub(a, b):
        return a - b

    def _mul(a, b):
        return a * b

    def _div(a, b):
        return a / b

    return {"_add": _add, "_sub": _sub, "_mul": _mul, "_div": _div}


def _rounded_ops(device) -> dict:
    """The four operations as libdevice's round-to-nearest intrinsics (never fused)."""
    from numba.cuda import libdevice

    def _add(a, b):
        return libdevice.dadd_rn(a, b)

    def _sub(a, b):  # a - b is a + (-b) in IEEE arithmetic; libdevice has no dsub_rn
        return libdevice.dadd_rn(a, -b)

    def _mul(a, b):
        return libdevice.dmul_rn(a, b)

    def _div(a, b):
        return libdevice.ddiv_rn(a, b)

    return {"_add": device(_add), "_sub": device(_sub), "_mul": device(_mul), "_div": device(_div)}


def device_function(func, ops: dict, device: Callable) -> Callable:
    """``func`` (an njit function) rebuilt from ``device_source`` with the operations ``ops``
    and its module's globals (X_CLIP, X_FAR, ...), wrapped by ``device``."""
    namespace = dict(func.py_func.__globals__)
    namespace.update(ops)
    code = compile(device_source(func), f"<device source of {func.__name__}>", "exec")
    exec(code, namespace)
    return device(namespace[func.__name__])


# ---------------------------------------------------------------- the kernels


def build(wrap: bool = False) -> tuple:
    """(kernel with the tables in shared memory, kernel reading them from global memory).

    On a GPU the operations are libdevice's rounded ones, in the simulator Python's (the same
    IEEE doubles). ``wrap``: in the simulator, make the device functions cuda.jit(device=True)
    ones too (by default they stay Python functions there, which is what the simulator makes
    of device functions anyway, minus its 4 us per call); on a GPU they always are."""
    require()
    sim = simulated()
    wrap = True if not sim else bool(wrap)  # device code calls device functions only

    def device(f):
        return cuda.jit(device=True)(f) if wrap else f

    ops = _plain_ops() if sim else _rounded_ops(device)
    ops = {k: device(f) for k, f in ops.items()} if (sim and wrap) else ops
    add, mul = ops["_add"], ops["_mul"]
    force_d = device_function(force, ops, device)
    fate_d = device_function(fate_code, ops, device)

    def run(i, x, v, amp, fate, when, n_periods, period0, steps, par, kw, kV2, dg, de):
        """Start i over n_periods (``_kernels.period_of_tile`` for one lane, same operations);
        returns at its label, leaving the last section state before it. ``par``: kick0_w,
        kick0_V2, alpha, cubic and the packed fate rule."""
        k0w, k0V2, alpha, cubic = par[0], par[1], par[2], par[3]
        rule = (par[4], par[5], par[6], par[7])
        s = dg.size
        n_steps = kw.size // s
        xi = x[i]
        vi = v[i]
        ai = amp[i]
        for p in range(n_periods):
            step0 = (period0 + p) * steps
            xs = xi  # the section state, kept if the start dies in this period
            vs = vi
            vi = add(vi, mul(k0w, force_d(xi, k0V2, alpha, cubic)))
            for k in range(n_steps):
                for st in range(s):
                    j = k * s + st
                    xi = add(xi, mul(dg[st], vi))
                    ve = mul(vi, de[st])
                    if st == s - 1:
                        ai = max(ai, abs(min(xi, 1.0)))
                        code = fate_d(xi, ve, rule)
                        if code != 0.0:
                            fate[i] = np.int8(code)
                            when[i] = step0 + k + 1
                            amp[i] = ai
                            x[i] = xs
                            v[i] = vs
                            return
                    vi = add(ve, mul(kw[j], force_d(xi, kV2[j], alpha, cubic)))
        x[i] = xi
        v[i] = vi
        amp[i] = ai

    run_d = device(run)

    @cuda.jit
    def shared_kernel(x, v, amp, fate, when, n_periods, period0, steps, par, kw, kV2, dg, de):
        # one dynamic shared buffer: kick_w | kick_V2 | drift_g | drift_e
        buf = cuda.shared.array(0, dtype=float64)
        n = kw.size
        s = dg.size
        t = cuda.threadIdx.x
        for k in range(t, n, cuda.blockDim.x):
            buf[k] = kw[k]
            buf[n + k] = kV2[k]
        for k in range(t, s, cuda.blockDim.x):
            buf[2 * n + k] = dg[k]
            buf[2 * n + s + k] = de[k]
        cuda.syncthreads()
        i = cuda.grid(1)
        if i < x.size:
            kw, kV2 = buf[0:n], buf[n : 2 * n]
            dg, de = buf[2 * n : 2 * n + s], buf[2 * n + s : 2 * n + 2 * s]
            run_d(i, x, v, amp, fate, when, n_periods, period0, steps, par, kw, kV2, dg, de)

    @cuda.jit
    def global_kernel(x, v, amp, fate, when, n_periods, period0, steps, par, kw, kV2, dg, de):
        i = cuda.grid(1)
        if i < x.size:
            run_d(i, x, v, amp, fate, when, n_periods, period0, steps, par, kw, kV2, dg, de)

    return shared_kernel, global_kernel


@functools.cache
def _kernels():
    return build()


def _check_state(x, v, amp, fate, when, active) -> np.ndarray:
    n = np.shape(x)[0] if np.ndim(x) == 1 else -1
    for name, a, dtype in (
        ("x", x, np.float64),
        ("v", v, np.float64),
        ("amp", amp, np.float64),
        ("fate", fate, np.int8),
        ("when", when, np.int64),
    ):
        if not isinstance(a, np.ndarray) or a.ndim != 1 or a.dtype != dtype or a.size != n:
            raise ValueError(
                f"{name} must be a 1-d {np.dtype(dtype).name} array of the size of x ({n}), "
                f"got {type(a).__name__} {getattr(a, 'dtype', '')} {np.shape(a)}"
            )
    active = np.asarray(active)
    if active.ndim != 1 or not np.issubdtype(active.dtype, np.integer):
        raise ValueError(f"active must be a 1-d integer array, got {active.dtype} {active.shape}")
    if active.size and (active.min() < 0 or active.max() >= n):
        raise ValueError(f"active holds indices out of range 0 .. {n - 1}")
    return active


def cuda_ensemble(
    x,
    v,
    amp,
    fate,
    when,
    active,
    n_periods,
    period0,
    steps,
    tab,
    model,
    rule,
    tile=TILE,
    record=None,
    *,
    shared_bytes=SHARED_BYTES,
) -> None:
    """``_kernels.ensemble_kernel`` on the GPU, with its arguments and semantics: advance the
    trajectories ``active`` by n_periods, in place (x, v: section states, a trajectory that dies
    keeps its last one; amp; fate codes and the step numbers ``when`` of the labels). ``tile``
    is the number of threads per block. ``record`` (section states) is not supported: a
    ValueError if it is given non-empty. The arrays are copied to the device and back on every
    call; tables above ``shared_bytes`` are read from global memory."""
    if record is not None and np.shape(record)[0] > 0:
        raise ValueError(NO_RECORD)
    require()
    active = _check_state(x, v, amp, fate, when, active)
    if n_periods < 0 or tile < 1:
        raise ValueError(f"n_periods = {n_periods} and tile = {tile}: need >= 0 and >= 1")
    if active.size == 0 or n_periods == 0:
        return
    kick0_w, kick0_V2, kick_w, kick_V2, drift_g, drift_e, s = tab
    kick_w, kick_V2 = (np.ascontiguousarray(a, dtype=np.float64) for a in (kick_w, kick_V2))
    drift_g, drift_e = (np.ascontiguousarray(a, dtype=np.float64) for a in (drift_g, drift_e))
    if drift_g.size != s or drift_e.size != s or kick_w.size != kick_V2.size or kick_w.size % s:
        raise ValueError("tab is inconsistent: use Tables.packed()")
    par = np.array([kick0_w, kick0_V2, *model, *rule], dtype=np.float64)
    if par.size != 8:
        raise ValueError("model and rule must be (alpha, cubic) and FateRule.packed()")
    shared_kernel, global_kernel = _kernels()
    nbytes = 8 * (2 * kick_w.size + 2 * s)
    kernel = shared_kernel if nbytes <= shared_bytes else global_kernel
    nbytes = nbytes if nbytes <= shared_bytes else 0
    d = [cuda.to_device(np.ascontiguousarray(a[active])) for a in (x, v, amp, fate, when)]
    tables = [cuda.to_device(a) for a in (par, kick_w, kick_V2, drift_g, drift_e)]
    blocks = (active.size + tile - 1) // tile
    kernel[blocks, tile, 0, nbytes](*d, int(n_periods), int(period0), int(steps), *tables)
    for a, da in zip((x, v, amp, fate, when), d, strict=True):
        a[active] = da.copy_to_host()


def ensemble_function(record: bool = False) -> Callable[..., None]:
    """``cuda_ensemble``, once it is known to run here (``require``); a ValueError for
    ``record``, which the GPU kernel does not support."""
    if record:
        raise ValueError(NO_RECORD)
    require()
    return cuda_ensemble
