"""MuJoCo's C API for numba-compiled code: function addresses, mjData offsets, raw memory.

Compiled loops (:mod:`rhonn_mj.plant.batch_plant`) call MuJoCo's C functions directly,
without the Python bindings in between, on the ``MjModel._address`` / ``MjData._address``
of the plant's own model and data (the same ``libmujoco`` the bindings use, loaded with
ctypes). Everything they need is handed to them as plain integers, so the compiled code
is cached by numba like any other (a ctypes function object as a global is not
cacheable; an address given as an argument is):

- :func:`functions`: the addresses of ``mj_step``, ``mj_step1``, ``mj_step2`` and
  ``mj_forward``;
- :func:`data_offsets`: the byte offsets in ``mjData`` of ``time`` and of the
  ``number`` counters of the instability warnings (bad position, velocity,
  acceleration), found once per process by writing marker values through the bindings
  and locating them in the struct's memory (each found twice, with two markers);
- the intrinsics :func:`call_md` (call ``void f(const mjModel*, mjData*)`` at an
  address), :func:`load_f64`, :func:`store_f64` and :func:`load_i32` (a double or an
  int at an address), usable only inside numba-compiled code.

:func:`advance` steps one control period the way
:meth:`~rhonn_mj.plant.mujoco_plant.MujocoPlant.advance` does (``mj_step2``, then
``n_substeps - 1`` times ``mj_step``, then ``mj_step1``); :func:`bare_steps` is the
bare physics of a batch, ``mj_step`` only, each thread stepping its own rows over the
whole horizon (the yardstick of the fleet benchmark); :func:`replay_steps` the physics
of recorded trajectories (their controls and disturbance written before each step).
"""

from __future__ import annotations

import ctypes
import glob
import os
from functools import cache

import mujoco
import numba
import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

__all__ = [
    "library",
    "functions",
    "data_offsets",
    "INSTABILITY_WARNINGS",
    "call_md",
    "load_f64",
    "store_f64",
    "load_i32",
    "advance",
    "bare_steps",
    "replay_steps",
]

#: The warnings after which MuJoCo resets the state (MujocoPlant.advance raises on them).
INSTABILITY_WARNINGS = (
    mujoco.mjtWarning.mjWARN_BADQPOS,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQACC,
)


@cache
def library() -> ctypes.CDLL:
    """The ``libmujoco`` shared library of the installed bindings."""
    found = sorted(glob.glob(os.path.join(os.path.dirname(mujoco.__file__), "libmujoco.so*")))
    found += sorted(glob.glob(os.path.join(os.path.dirname(mujoco.__file__), "libmujoco*.dylib")))
    if not found:
        raise RuntimeError(f"no libmujoco shared library beside {mujoco.__file__}")
    return ctypes.CDLL(found[0])


@cache
def functions() -> dict[str, int]:
    """Addresses of the C functions the compiled loops call, by name."""
    lib = library()
    return {
        name: ctypes.cast(getattr(lib, name), ctypes.c_void_p).value
        for name in ("mj_step", "mj_step1", "mj_step2", "mj_forward")
    }


def _scan(base: int, stop: int, width: int, ctype, value, check, hint: int = 0) -> int:
    """The first offset in ``[hint, stop)``, else in ``[0, hint)`` (step ``width``),
    holding ``value`` where ``check(offset)`` holds too."""
    chunk = 256
    dtype = np.float64 if ctype is ctypes.c_double else np.int32
    hint = hint - hint % width if 0 <= hint < stop else 0
    for lo, hi in ((hint, stop), (0, hint)):
        for start in range(lo, hi, chunk):
            n = min(chunk, hi - start) // width
            raw = np.frombuffer(ctypes.string_at(base + start, n * width), dtype=dtype)
            for i in np.flatnonzero(raw == value):
                offset = start + int(i) * width
                if check(offset):
                    return offset
    raise RuntimeError("could not locate a field of mjData in memory")


@cache
def data_offsets() -> tuple[int, tuple[int, ...]]:
    """``(time, (number of each of INSTABILITY_WARNINGS))``: byte offsets in ``mjData``.

    Found on a scratch ``MjData``: a marker is written through the bindings and looked
    up in the struct's memory, then confirmed with a second marker. ``time`` is searched
    from the struct's start (so every byte read lies before it, inside the struct), the
    warning counters before ``time`` (they precede it in ``mjdata.h``). Both searches
    start a little before ``energy`` (the bindings' view of it lies in the struct, just
    after ``time``; some 160 kB into it), then cover the rest: the markers decide.
    """
    model = mujoco.MjModel.from_xml_string("<mujoco><worldbody/></mujoco>")
    data = mujoco.MjData(model)
    base = data._address
    limit = 1 << 24
    try:
        hint = data.energy.__array_interface__["data"][0] - base - 1024
    except (AttributeError, KeyError, TypeError):
        hint = 0

    def time_at(offset: int) -> bool:
        data.time = -7.25e-301
        ok = ctypes.c_double.from_address(base + offset).value == -7.25e-301
        data.time = 0.0
        return ok

    data.time = 3.0517578125e-277
    t_off = _scan(base, limit, 8, ctypes.c_double, 3.0517578125e-277, time_at, hint)
    data.time = 0.0
    offsets = []
    for w in INSTABILITY_WARNINGS:
        stat = data.warning[int(w)]

        def number_at(offset: int, stat=stat) -> bool:
            stat.number = 0x1F2E3D4C
            ok = ctypes.c_int.from_address(base + offset).value == 0x1F2E3D4C
            stat.number = 0
            return ok

        stat.number = 0x5A6B7C0D
        offsets.append(_scan(base, t_off, 4, ctypes.c_int, 0x5A6B7C0D, number_at, hint))
        stat.number = 0
    return t_off, tuple(offsets)


# -- intrinsics: raw calls and memory access, for numba-compiled code only ----------------
_VOIDP = ir.IntType(8).as_pointer()


@intrinsic
def call_md(typingctx, fn, m, d):  # noqa: ARG001
    """Call ``void fn(const mjModel* m, mjData* d)``; all three are addresses (int)."""
    sig = types.void(types.intp, types.intp, types.intp)

    def codegen(context, builder, signature, args):
        fnty = ir.FunctionType(ir.VoidType(), [_VOIDP, _VOIDP])
        f = builder.inttoptr(args[0], fnty.as_pointer())
        builder.call(f, [builder.inttoptr(args[1], _VOIDP), builder.inttoptr(args[2], _VOIDP)])
        return context.get_dummy_value()

    return sig, codegen


@intrinsic
def load_f64(typingctx, addr):  # noqa: ARG001
    """The double at address ``addr``."""
    sig = types.float64(types.intp)

    def codegen(context, builder, signature, args):
        return builder.load(builder.inttoptr(args[0], ir.DoubleType().as_pointer()))

    return sig, codegen


@intrinsic
def store_f64(typingctx, addr, value):  # noqa: ARG001
    """Write the double ``value`` at address ``addr``."""
    sig = types.void(types.intp, types.float64)

    def codegen(context, builder, signature, args):
        builder.store(args[1], builder.inttoptr(args[0], ir.DoubleType().as_pointer()))
        return context.get_dummy_value()

    return sig, codegen


@intrinsic
def load_i32(typingctx, addr):  # noqa: ARG001
    """The int (32 bits) at address ``addr``, as int64."""
    sig = types.int64(types.intp)

    def codegen(context, builder, signature, args):
        value = builder.load(builder.inttoptr(args[0], ir.IntType(32).as_pointer()))
        return builder.sext(value, ir.IntType(64))

    return sig, codegen


@numba.njit(cache=True)
def advance(fns, m, d, n_sub):  # pragma: no cover - compiled
    """One control period of MujocoPlant.advance: mj_step2, (n_sub - 1) mj_step, mj_step1.

    ``fns`` = (mj_step, mj_step1, mj_step2) addresses; ``m``, ``d`` the model and data.
    """
    call_md(fns[2], m, d)
    for _ in range(n_sub - 1):
        call_md(fns[0], m, d)
    call_md(fns[1], m, d)


@numba.njit(cache=True, parallel=True)
def bare_steps(step, models, datas, nstep):  # pragma: no cover - compiled
    """``nstep`` bare ``mj_step`` of every row, rows spread over numba's threads.

    ``step`` the address of mj_step, ``models``/``datas`` (nsim,) addresses. Each thread
    runs its rows' whole horizon: no synchronisation per step.
    """
    for i in numba.prange(models.shape[0]):
        m, d = models[i], datas[i]
        for _ in range(nstep):
            call_md(step, m, d)


@numba.njit(cache=True, parallel=True)
def replay_steps(step, models, datas, ctrl, qfrc, u, d, stop, n_sub):  # pragma: no cover
    """The physics of recorded runs: for every row ``i`` and step ``k < stop[i]``, write
    ``u[i, k]`` to the control at address ``ctrl[i]`` and ``d[k]`` to the force at
    ``qfrc[i]``, then ``n_sub`` times ``mj_step``; rows spread over numba's threads."""
    for i in numba.prange(models.shape[0]):
        m, dd = models[i], datas[i]
        for k in range(stop[i]):
            store_f64(ctrl[i], u[i, k])
            store_f64(qfrc[i], d[k])
            for _ in range(n_sub):
                call_md(step, m, dd)
