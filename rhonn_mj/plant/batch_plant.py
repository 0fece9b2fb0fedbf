"""Many plants as one: rows of :class:`MujocoPlant`, and their closed loop compiled.

:class:`BatchPlant` holds ``nsim`` plants of one MJCF (the same structure; parameters,
sensor noise and seeds may differ) behind the plant's control surface with a leading
row axis: :meth:`BatchPlant.measure` returns (nsim,) sensed outputs,
:meth:`BatchPlant.actuate` takes (nsim,) controls, :meth:`BatchPlant.advance` steps every
live row one control period, and marks (instead of raising) a row that MuJoCo found
unstable. Each row is its own :class:`MujocoPlant`, with its own sensor model and seeded
noise stream, so row ``i`` is exactly the plant it was built as.

:meth:`BatchPlant.runner` gives the same sampled-data loop as :func:`rhonn_mj.sim.loop.simulate`,
for every row and a stretch of control steps ``[k0, k1)``, compiled with numba: per row
and step ::

    clean = sensordata[adr]                      # raw memory of the row's MjData
    y     = Q(delayed(clean) + noise)            # the row's SensorModel, reproduced
    x_true[k] = qpos, qvel, qacc of the dof      # the truth, for the record
    kernel(y, r_k, args, i, i + 1)               # the controller's compiled step, row i
    ctrl[a] = u; qfrc_applied[dof] = d_k
    mj_step2; (n_substeps - 1) x mj_step; mj_step1     # via MuJoCo's C API (mujoco_c)
    stop the row if its controller went non-finite or MuJoCo flagged an instability

The rows run in groups (16 by default, :data:`rhonn_mj.sim.compiled_loop.GROUP`): each
group runs its whole stretch on its own, one controller call per step for its rows (a
controller's per-call cost is shared; a call that reports a non-finite row is undone
and redone row by row, so exactly that row stops); with ``parallel`` the groups are
spread over numba's threads, with no synchronisation per step. The sensor model is that of
:mod:`rhonn_mj.plant.sensors`, step for step: the suite's delay buffer, the noise drawn
from the row's own generator in the same blocks (pre-drawn for the stretch), and the
quantization; the row's SensorModel is left as if it had been called for every step.

The loop calls the controller's kernel as a global of a small generated module (one per
kernel, written to a cache directory and cached by numba, see :func:`compiled_loop`):
numba caches no function that takes another compiled function as an argument.

A plant whose control-side methods are not :class:`MujocoPlant`'s own (a subclass, a
test that patches ``advance`` to inject a fault) has no compiled loop
(:func:`compiled_surface` is False); the Python loop runs it.
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import sys
import tempfile
import time as _time
from collections.abc import Sequence
from functools import cache
from pathlib import Path

import numba
import numpy as np

from rhonn_mj.plant import mujoco_c
from rhonn_mj.plant.mujoco_plant import MujocoPlant
from rhonn_mj.plant.sensors import _NOISE_BLOCK, SensorModel

__all__ = ["BatchPlant", "compiled_surface", "compiled_loop"]

# Columns of the per-row address table.
_M, _D, _SENSOR, _CTRL, _QFRC, _QPOS, _QVEL, _QACC, _TIME, _W0, _W1, _W2 = range(12)
_NADDR = 12

# MujocoPlant's own methods, as imported: a patched or overridden one has no compiled twin.
_NATIVE = {
    name: getattr(MujocoPlant, name)
    for name in ("measure", "_clean_reading", "actuate", "advance", "true_state")
}
_SENSOR_CALL = SensorModel.__call__


def compiled_surface(plant) -> bool:
    """True if ``plant`` is a :class:`MujocoPlant` whose measure, actuate, advance and
    true_state are the class's own (so the compiled loop reproduces them)."""
    if type(plant) is not MujocoPlant or type(plant.sensor_model) is not SensorModel:
        return False
    if SensorModel.__call__ is not _SENSOR_CALL:
        return False
    if any(getattr(MujocoPlant, name) is not func for name, func in _NATIVE.items()):
        return False
    own = vars(plant)
    if any(name in own for name in ("actuate", "advance", "true_state")):
        return False
    measure = own.get("measure")
    return measure is None or getattr(measure, "__func__", None) is _NATIVE["_clean_reading"]


class BatchPlant:
    """``nsim`` MuJoCo plants of one structure, as one plant with a leading row axis.

    Parameters
    ----------
    plants : the rows, each a :class:`MujocoPlant` (kept, not copied: the batch drives
        their own MjData and sensor models). They must share the MJCF structure, the
        actuator, sensor, relative degree, control period and the sensor's delay.

    Raises
    ------
    ValueError
        If the rows differ in any of those.
    """

    def __init__(self, plants: Sequence[MujocoPlant]) -> None:
        plants = list(plants)
        if not plants:
            raise ValueError("a batch plant needs at least one plant")
        first = plants[0]
        same = (
            "n_substeps",
            "control_period",
            "relative_degree",
            "sensor_adr",
            "actuator_id",
            "dof",
            "qpos_adr",
            "ctrl_range",
        )
        for i, p in enumerate(plants[1:], start=1):
            for name in same:
                if getattr(p, name) != getattr(first, name):
                    raise ValueError(
                        f"batch plant: row {i} differs from row 0 in {name} "
                        f"({getattr(p, name)!r} != {getattr(first, name)!r})"
                    )
            for name in ("nq", "nv", "nu", "na", "nsensordata"):
                if getattr(p.model, name) != getattr(first.model, name):
                    raise ValueError(f"batch plant: row {i} has another model structure ({name})")
            if p.sensor_model.delay_steps != first.sensor_model.delay_steps:
                raise ValueError("batch plant: every row needs the same sensor delay")
        self.plants = plants
        self.nsim = len(plants)
        self.control_period = first.control_period
        self.n_substeps = first.n_substeps
        self.relative_degree = first.relative_degree
        self.ctrl_range = first.ctrl_range
        #: True for a row that MuJoCo found unstable in :meth:`advance` (then not stepped)
        self.unstable = np.zeros(self.nsim, dtype=bool)
        self.compiled = all(compiled_surface(p) for p in plants)
        self._addr = self._addresses() if self.compiled else None

    def _addresses(self) -> np.ndarray:
        t_off, w_off = mujoco_c.data_offsets()
        addr = np.empty((self.nsim, _NADDR), dtype=np.int64)
        for i, p in enumerate(self.plants):
            d = p.data
            addr[i, _M], addr[i, _D] = p.model._address, d._address
            addr[i, _SENSOR] = d.sensordata[p.sensor_adr :].ctypes.data
            addr[i, _CTRL] = d.ctrl[p.actuator_id :].ctypes.data
            addr[i, _QFRC] = d.qfrc_applied[p.dof :].ctypes.data
            addr[i, _QPOS] = d.qpos[p.qpos_adr :].ctypes.data
            addr[i, _QVEL] = d.qvel[p.dof :].ctypes.data
            addr[i, _QACC] = d.qacc[p.dof :].ctypes.data
            addr[i, _TIME] = d._address + t_off
            addr[i, _W0 : _W2 + 1] = [d._address + off for off in w_off]
        return addr

    # -- the plant's control surface, one row per plant ---------------------------------
    def reset(self) -> None:
        """Reset every row (its keyframe and its sensor model)."""
        for p in self.plants:
            p.reset()
        self.unstable[:] = False

    def measure(self) -> np.ndarray:
        """(nsim,) sensed outputs, each through its row's sensor model."""
        return np.array([p.measure() for p in self.plants])

    def actuate(self, u: np.ndarray, d) -> None:
        """Set row ``i``'s control to ``u[i]`` and its disturbance torque to ``d`` (or ``d[i]``)."""
        d = np.broadcast_to(d, (self.nsim,))
        for i, p in enumerate(self.plants):
            p.actuate(u[i], d[i])

    def advance(self, rows: np.ndarray | None = None) -> None:
        """Step every row (or those where ``rows`` is True) that is not :attr:`unstable`.

        A row that MuJoCo finds unstable is marked in :attr:`unstable`, not raised.
        """
        for i, p in enumerate(self.plants):
            if self.unstable[i] or (rows is not None and not rows[i]):
                continue
            try:
                p.advance()
            except FloatingPointError:
                self.unstable[i] = True

    def true_state(self, out: np.ndarray | None = None) -> np.ndarray:
        """Truth: (nsim, rho) ``[q, q', q''][:rho]`` of every row."""
        x = np.empty((self.nsim, self.relative_degree)) if out is None else out
        for i, p in enumerate(self.plants):
            p.true_state(x[i])
        return x

    # -- the compiled loop --------------------------------------------------------------
    def runner(
        self,
        controller,
        *,
        reference: np.ndarray,
        disturbance: np.ndarray,
        y: np.ndarray,
        x_true: np.ndarray,
        parts: np.ndarray,
        stop: np.ndarray,
        code: np.ndarray,
        parallel: bool = False,
        group: int = 1,
    ):
        """The closed loop of every row, prepared once: returns ``run(k0, k1)``, which
        runs every live row (``code == 0``) for steps ``[k0, k1)``; call it for
        consecutive stretches of one run (nothing else may step the plants or the
        controller meanwhile); each call costs a few microseconds besides the steps.

        ``controller`` gives ``kernel_args()`` (one row per plant); the record goes to
        ``y`` (nsim, N), ``x_true`` (nsim, N, rho) and ``parts`` (nsim, N, C): the first
        C columns of the controller's outputs. A row that stops sets ``stop[i]`` to the
        number of steps it recorded and ``code[i]`` to 1 (its controller went
        non-finite) or 2 (MuJoCo found the physics unstable, and reset it); a row that
        completes the stretch sets ``stop[i] = k1``.

        Rows run in groups of ``group``: a group's rows step in lockstep within the
        group (one controller call for its live rows; if that call reports a non-finite
        row, the rows are put back and stepped one by one, to stop exactly the rows
        that went non-finite), the groups each on their own over the whole stretch,
        spread over numba's threads if ``parallel``. Rows never interact, so every
        grouping gives the same numbers.
        """
        if not self.compiled:
            raise RuntimeError("this batch plant has no compiled loop (compiled is False)")
        kernel, args = controller.kernel_args()
        outputs = controller.outputs
        if controller.nsim != self.nsim or outputs.shape[0] != self.nsim:
            raise ValueError(f"the controller drives {controller.nsim} rows, not {self.nsim}")
        loop = compiled_loop(kernel, len(args))
        compiled = loop.run_parallel if parallel and self.nsim > 1 else loop.run_serial
        fns = mujoco_c.functions()
        fns = (fns["mj_step"], fns["mj_step1"], fns["mj_step2"])
        # room to save the rows of the controller's per-row arrays (leading axis nsim)
        saved = tuple(np.empty_like(a) if a.shape[0] == self.nsim else a.copy() for a in args)
        models = [p.sensor_model for p in self.plants]
        corrupted = [i for i, sm in enumerate(models) if not sm.is_ideal]
        s0 = np.array([sm._k for sm in models], dtype=np.int64)  # each model's step count
        buf = np.array([sm._buffer for sm in models], dtype=float)
        noise_std = np.array([sm.config.noise_std for sm in models], dtype=float)
        quant = np.array([sm.config.quantization for sm in models], dtype=float)
        no_noise, no_base = np.zeros((self.nsim, 0)), np.zeros(self.nsim, dtype=np.int64)
        noisy = bool(np.any(noise_std > 0))
        ybuf = np.zeros(self.nsim)
        size, n_sub, addr = max(1, int(group)), self.n_substeps, self._addr

        def run(k0: int, k1: int) -> None:
            running = code == 0
            live = np.flatnonzero(running)
            if k1 <= k0 or live.size == 0:
                return
            noise, base = (
                self._noise(live, s0, k1 - k0, noise_std) if noisy else (no_noise, no_base)
            )
            compiled(
                size,
                k0,
                k1,
                addr,
                fns,
                n_sub,
                s0,
                buf,
                noise_std,
                quant,
                noise,
                base,
                reference,
                disturbance,
                ybuf,
                y,
                x_true,
                parts,
                outputs,
                args,
                saved,
                stop,
                code,
            )
            s0[live] += stop[live] - k0
            # leave each sensor model as if called every step (an ideal one is not called:
            # the plant reads the clean value)
            for i in corrupted:
                if running[i]:
                    models[i]._k = int(s0[i])
                    models[i]._buffer[:] = buf[i]
            self.unstable[live] = code[live] == 2

        # Compile (or load from numba's cache) now, not in the first stretch, whose time is
        # the loop's: an empty stretch at the rows' current step changes nothing.
        live = code == 0
        if live.any():
            k_now = int(stop[live].max())
            compiled(size, k_now, k_now, addr, fns, n_sub, s0, buf, noise_std, quant,
                     no_noise, no_base, reference, disturbance, ybuf, y, x_true, parts,
                     outputs, args, saved, stop, code)  # fmt: skip
        return run

    def _noise(self, live, s0, steps, noise_std):
        """Each live row's noise for sensor steps ``[s0, s0 + steps)``, drawn from its
        SensorModel's generator in its blocks (the block under way is the model's own):
        (nsim, W) and the sensor step of column 0 of each row."""
        base = np.zeros(self.nsim, dtype=np.int64)
        rows = [i for i in live if noise_std[i] > 0]
        if not rows:
            return np.zeros((self.nsim, 0)), base
        b0 = s0 // _NOISE_BLOCK
        b1 = (s0 + steps - 1) // _NOISE_BLOCK + 1
        width = int(max(b1[i] - b0[i] for i in rows)) * _NOISE_BLOCK
        noise = np.zeros((self.nsim, width))
        for i in rows:
            sm = self.plants[i].sensor_model
            blocks = []
            for b in range(int(b0[i]), int(b1[i])):
                if b * _NOISE_BLOCK < sm._k:  # drawn already (the block under way)
                    blocks.append(sm._noise)
                else:  # as SensorModel.__call__ draws it, at the block's first step
                    sm._noise = sm._rng.standard_normal(_NOISE_BLOCK) * sm.config.noise_std
                    blocks.append(sm._noise)
            noise[i, : len(blocks) * _NOISE_BLOCK] = np.concatenate(blocks)
            base[i] = b0[i] * _NOISE_BLOCK
        return noise, base

    def bare_steps(self, steps: int) -> None:
        """``steps`` bare ``mj_step`` of every row, spread over numba's threads (the
        physics alone, no control: the yardstick of the fleet benchmark)."""
        if not self.compiled:
            raise RuntimeError("this batch plant has no compiled loop (compiled is False)")
        mujoco_c.bare_steps(
            mujoco_c.functions()["mj_step"],
            np.ascontiguousarray(self._addr[:, _M]),
            np.ascontiguousarray(self._addr[:, _D]),
            int(steps),
        )

    def replay(self, u: np.ndarray, disturbance: np.ndarray, stop: np.ndarray) -> None:
        """The physics alone of recorded runs: row ``i`` stepped ``stop[i]`` control
        periods with the recorded controls ``u[i]`` and the disturbance (plain
        ``mj_step``, rows spread over numba's threads): the yardstick of what the
        physics of a closed loop costs, which depends on the trajectory."""
        if not self.compiled:
            raise RuntimeError("this batch plant has no compiled loop (compiled is False)")
        a = self._addr
        mujoco_c.replay_steps(
            mujoco_c.functions()["mj_step"],
            np.ascontiguousarray(a[:, _M]),
            np.ascontiguousarray(a[:, _D]),
            np.ascontiguousarray(a[:, _CTRL]),
            np.ascontiguousarray(a[:, _QFRC]),
            np.ascontiguousarray(u, dtype=float),
            np.ascontiguousarray(disturbance, dtype=float),
            np.asarray(stop, dtype=np.int64),
            self.n_substeps,
        )


# -- the generated loop, one module per controller kernel ---------------------------------
_TEMPLATE = '''"""Generated by rhonn_mj.plant.batch_plant for {module}.{name}; do not edit.

The compiled closed loop of BatchPlant.runner with the kernel {module}.{name}
(sources hash {digest}).
"""

import numba
from rhonn_mj.plant.mujoco_c import advance, load_f64, load_i32, store_f64
from {module} import {name} as kernel


@numba.njit(cache=True)
def measure_row(i, k, s, addr, buf, std, q, noise, base, y, x_true, ybuf):
    """The sensed output of row i at step k (its sensor model's step s), and the truth."""
    nbuf = buf.shape[1]
    clean = load_f64(addr[i, {SENSOR}])
    if nbuf > 1:  # the suite's delay buffer (SensorModel.__call__)
        if s == 0:
            for j in range(nbuf):
                buf[i, j] = clean
        buf[i, s % nbuf] = clean
        value = buf[i, (s + 1) % nbuf]
    else:
        value = clean
    if std > 0.0:
        value += noise[i, s - base[i]]
    if q > 0.0:
        r = value / q
        if abs(r) < 4503599627370496.0:  # 2**52: above it every float is integral
            value = q * round(r)  # round half to even, as Python's round
        else:  # integral already (or not finite: stays so; Python's round raises)
            value = q * r
    y[i, k] = value
    ybuf[i] = value
    rho = x_true.shape[2]
    x_true[i, k, 0] = load_f64(addr[i, {QPOS}])
    if rho > 1:
        x_true[i, k, 1] = load_f64(addr[i, {QVEL}])
    if rho > 2:
        x_true[i, k, 2] = load_f64(addr[i, {QACC}])


@numba.njit(cache=True)
def save(args, saved, lo, hi, nsim):
    """Copy rows lo:hi of the controller's per-row arrays (leading axis nsim) aside."""
{save}


@numba.njit(cache=True)
def restore(args, saved, lo, hi, nsim):
    """Put rows lo:hi of the controller's per-row arrays back."""
{restore}


@numba.njit(cache=True)
def run_group(lo, hi, k0, k1, addr, fns, n_sub, s0, buf, noise_std, quant, noise, base,
              reference, disturbance, ybuf, y, x_true, parts, outputs, args, saved, stop, code):
    """Steps k0:k1 of the live rows lo:hi, in lockstep within the group."""
    nsim = addr.shape[0]
    ncol = parts.shape[2]
    k = k0
    for k in range(k0, k1):
        live = 0
        for i in range(lo, hi):
            if code[i] == 0:
                measure_row(i, k, s0[i] + (k - k0), addr, buf, noise_std[i], quant[i], noise,
                            base, y, x_true, ybuf)
                live += 1
        if live == 0:
            return
        ref = reference[k : k + 1]
        i = lo
        while i < hi:  # the controller on each stretch of consecutive live rows
            if code[i] != 0:
                i += 1
                continue
            j = i + 1
            while j < hi and code[j] == 0:
                j += 1
            if j - i == 1:
                if not kernel(ybuf, ref, args, i, j):
                    code[i] = -1
            else:
                save(args, saved, i, j, nsim)
                if not kernel(ybuf, ref, args, i, j):  # which rows? step them one by one
                    restore(args, saved, i, j, nsim)
                    for r in range(i, j):
                        if not kernel(ybuf, ref, args, r, r + 1):
                            code[r] = -1
            i = j
        for i in range(lo, hi):
            c = code[i]
            if c == 0 or c == -1:
                for col in range(ncol):
                    parts[i, k, col] = outputs[i, col]
            if c == -1:  # the controller went non-finite: the row stops here
                stop[i] = k + 1
                code[i] = 1
            elif c == 0:
                store_f64(addr[i, {CTRL}], outputs[i, 0])
                store_f64(addr[i, {QFRC}], disturbance[k])
                advance(fns, addr[i, {M}], addr[i, {D}], n_sub)
                if (
                    load_i32(addr[i, {W0}]) != 0
                    or load_i32(addr[i, {W1}]) != 0
                    or load_i32(addr[i, {W2}]) != 0
                ):  # MuJoCo found it unstable (and reset it): the row stops here
                    stop[i] = k + 1
                    code[i] = 2
    for i in range(lo, hi):
        if code[i] == 0:
            stop[i] = k1


@numba.njit(cache=True)
def run_serial(group, k0, k1, addr, fns, n_sub, s0, buf, noise_std, quant, noise, base,
               reference, disturbance, ybuf, y, x_true, parts, outputs, args, saved, stop,
               code):
    nsim = addr.shape[0]
    for g in range((nsim + group - 1) // group):
        run_group(g * group, min(nsim, (g + 1) * group), k0, k1, addr, fns, n_sub, s0, buf,
                  noise_std, quant, noise, base, reference, disturbance, ybuf, y, x_true,
                  parts, outputs, args, saved, stop, code)


@numba.njit(cache=True, parallel=True)
def run_parallel(group, k0, k1, addr, fns, n_sub, s0, buf, noise_std, quant, noise, base,
                 reference, disturbance, ybuf, y, x_true, parts, outputs, args, saved, stop,
                 code):
    nsim = addr.shape[0]
    for g in numba.prange((nsim + group - 1) // group):
        run_group(g * group, min(nsim, (g + 1) * group), k0, k1, addr, fns, n_sub, s0, buf,
                  noise_std, quant, noise, base, reference, disturbance, ybuf, y, x_true,
                  parts, outputs, args, saved, stop, code)
'''

_PACKAGE = Path(__file__).resolve().parents[1]


def _cache_dir() -> Path:
    """Where the generated loop modules (and numba's cache of them) live."""
    env = os.environ.get("RHONN_MJ_CACHE_DIR")
    if env:
        return Path(env)
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "rhonn_mj" / "loops"


def _digest(kernel_file: str | None) -> str:
    """A hash of everything the generated loop compiles in: the template, the controller
    package (the kernel and what it calls), this module, mujoco_c and numba's version
    (numba's cache does not notice a change in a callee's file)."""
    h = hashlib.sha256(_TEMPLATE.encode())
    files = sorted((_PACKAGE / "control").rglob("*.py"))
    files += [Path(__file__), Path(mujoco_c.__file__)]
    if kernel_file:
        files.append(Path(kernel_file))
    for f in files:
        h.update(str(f.relative_to(f.anchor)).encode())
        h.update(f.read_bytes())
    h.update(numba.__version__.encode())
    return h.hexdigest()[:16]


@cache
def compiled_loop(kernel, arity: int):
    """The generated module of the closed loop around ``kernel`` (``run_serial``,
    ``run_parallel``, ``run_group``), for ``args`` tuples of ``arity`` arrays, written
    once to the cache directory and imported.

    ``kernel`` must be a numba dispatcher defined at module scope.
    """
    func = getattr(kernel, "py_func", None)
    module, name = getattr(func, "__module__", None), getattr(func, "__qualname__", "")
    scoped = func is not None and module and "." not in name
    if not scoped or getattr(sys.modules[module], name, None) is not kernel:
        raise ValueError(
            f"the controller kernel {kernel!r} must be a numba function at module scope"
        )
    digest = _digest(getattr(sys.modules[module], "__file__", None))
    source = _TEMPLATE.format(
        module=module,
        name=name,
        digest=digest,
        save="\n".join(
            f"    a{j} = args[{j}]\n    s{j} = saved[{j}]\n"
            f"    if a{j}.shape[0] == nsim:\n        s{j}[lo:hi] = a{j}[lo:hi]"
            for j in range(arity)
        )
        or "    pass",
        restore="\n".join(
            f"    a{j} = args[{j}]\n    s{j} = saved[{j}]\n"
            f"    if a{j}.shape[0] == nsim:\n        a{j}[lo:hi] = s{j}[lo:hi]"
            for j in range(arity)
        )
        or "    pass",
        M=_M,
        D=_D,
        SENSOR=_SENSOR,
        CTRL=_CTRL,
        QFRC=_QFRC,
        QPOS=_QPOS,
        QVEL=_QVEL,
        QACC=_QACC,
        W0=_W0,
        W1=_W1,
        W2=_W2,
    )
    stem = f"loop_{module.replace('.', '_')}_{name}_{arity}"
    for directory in (_cache_dir(), Path(tempfile.gettempdir()) / f"rhonn_mj-loops-{os.getuid()}"):
        path = directory / f"{stem}_{digest}.py"
        try:
            directory.mkdir(parents=True, exist_ok=True)
            if not path.exists() or path.read_text() != source:
                tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
                tmp.write_text(source)
                os.replace(tmp, path)
        except OSError:
            continue
        # other versions of the sources, written over a week ago (another work tree of
        # the project may be using a newer one right now: leave those)
        for old in directory.glob(f"{stem}_*.py"):
            try:
                if old != path and _time.time() - old.stat().st_mtime > 7 * 86400:
                    old.unlink()
            except OSError:
                pass
        break
    else:
        raise RuntimeError(f"no writable directory for the compiled loop of {module}.{name}")
    # a top-level name in sys.modules: numba's cache imports the module by name on loading
    name = f"_rhonn_mj_{stem}_{digest}"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    try:
        spec.loader.exec_module(mod)
    except BaseException:
        del sys.modules[name]
        raise
    return mod
