"""Rerun recording of closed-loop runs: time series, events, run metadata and a 3D scene.

Time series are sent column-wise, many entities per call: each chunk of rows becomes one
Arrow record batch (one ``sim_time`` column, one ``Scalars`` column per entity, zero-copy
views of the loop's buffers where possible) that Rerun splits into one chunk per entity
(`rr.send_record_batch`). Per-call cost, not data volume, is what a recording costs (about
10 us per entity and call, measured), so signals of one kind share an entity as several
named series, and while the loop runs `Recorder.update` sends a chunk every `chunk_s`
simulated seconds but at most `max_rate_hz` times per wall-clock second: a loop that runs
100x faster than real time would otherwise send hundreds of chunks per second to a viewer
that draws 60. The encoding and writing happen in Rerun's own threads, in parallel with
the loop. Each `Recorder` owns its own `rr.RecordingStream`, so runs do not mix.

Entity tree (``rho`` = relative degree, series names in brackets)::

    /plant/y                 measured output [y]
    /reference/y_d           reference [y_d]
    /tracking/error          [y_d - x1 (true), y_d - y (measured)]
    /truth/x                 true normal-form state [x1 .. x_rho]       (truth channel)
    /truth/f, /truth/g       the plant's true f and g (after the loop)  (truth channel)
    /controller/<group>      the controller's signals, one entity per group named by the
                             controller (its Signal list), e.g. for the RHONN
                             /controller/control [u, u_main, I* u_s],
                             /controller/observer [x1_hat ..], /controller/weights ...
    /estimation/state_error  x - x_hat for every state the controller estimates
    /disturbance/d           [d]
    /events/<group>, /events/status     text log entries (signals with on/off texts)
    /run/config (YAML in markdown), /run/metrics (JSON)        static text documents
    /scene/<body>/<geom>     3D scene, see `Recorder.log_scene`

Every temporal row is on the ``sim_time`` timeline (a duration, in simulated seconds);
the time series have one row per control step.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import re
import time
import uuid
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa

# One encoder thread: on these 2-core machines it writes a finished 20 000-step run as fast
# as two (30 vs 37 ms) and, when streaming, leaves the other core to the control loop.
os.environ.setdefault("RERUN_SDK_NUM_CPUS", "1")

import rerun as rr  # noqa: E402
import rerun.blueprint as rrb  # noqa: E402
from rerun.chunk import RrdReader  # noqa: E402

from rhonn_mj.files import temporary_name  # noqa: E402
from rhonn_mj.sim.protocols import Signal  # noqa: E402

__all__ = ["MODES", "TIMELINE", "Recorder", "default_blueprint", "record", "series_entities"]

MODES = ("file", "spawn", "connect", "off")
TIMELINE = "sim_time"
DEFAULT_ADDRESS = "rerun+http://127.0.0.1:9876/proxy"

_PALETTE = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
]
_TRUTH = (40, 40, 40)
_SCALARS = rr.Scalars.descriptor_scalars()


def _color(i: int) -> tuple[int, int, int]:
    return _PALETTE[i % len(_PALETTE)]


def _get(data: Any, name: str) -> np.ndarray:
    # `type() is dict` first: the loop's buffers are a dict, and the ABC check is slow
    if type(data) is dict or isinstance(data, Mapping):
        return data[name]
    return getattr(data, name)


def _has(data: Any, name: str) -> bool:
    if type(data) is dict or isinstance(data, Mapping):
        return name in data
    return getattr(data, name, None) is not None


@dataclass(frozen=True)
class _Series:
    """One scalar entity: its series names and colours, and how to read its rows."""

    entity: str
    names: tuple[str, ...]
    colors: tuple[tuple[int, int, int], ...]
    read: Callable[[Any, slice], np.ndarray]  # (data, rows) -> (n,) or (n, k)
    step: bool = False  # draw as a step function
    at_end: bool = False  # computed after the loop (truth f, g): not streamed


def _field(name: str) -> Callable[[Any, slice], np.ndarray]:
    return lambda data, rows: _get(data, name)[rows]


def _tracking_error(data: Any, rows: slice) -> np.ndarray:
    y_d = _get(data, "reference")[rows, 0]
    return np.column_stack([y_d - _get(data, "x_true")[rows, 0], y_d - _get(data, "y")[rows]])


def _columns(columns: list[int]) -> Callable[[Any, slice], np.ndarray]:
    def read(data: Any, rows: slice) -> np.ndarray:
        return np.asarray(_get(data, "outputs")[rows][:, columns], dtype=np.float64)

    return read


def _groups(signals: Sequence[Signal]) -> dict[str, list[int]]:
    """Group name -> the columns of its signals, in the controller's order."""
    groups: dict[str, list[int]] = {}
    for i, s in enumerate(signals):
        groups.setdefault(s.group, []).append(i)
    return groups


def _state_error(columns: list[tuple[int, int]]) -> Callable[[Any, slice], np.ndarray]:
    """x_j - x_hat_j for (state index j, output column) pairs."""

    def read(data: Any, rows: slice) -> np.ndarray:
        x, out = _get(data, "x_true")[rows], _get(data, "outputs")[rows]
        return np.column_stack([x[:, j] - out[:, c] for j, c in columns])

    return read


def _state_estimate_columns(rho: int, signals: Sequence[Signal]) -> list[tuple[int, int]]:
    return [
        (int(s.estimates[1:]) - 1, i)
        for i, s in enumerate(signals)
        if s.estimates.startswith("x") and int(s.estimates[1:]) <= rho
    ]


def _series(rho: int, signals: Sequence[Signal]) -> list[_Series]:
    states = range(1, rho + 1)
    colors = tuple(_color(i) for i in range(rho))
    series = [
        _Series("/plant/y", ("y",), ((31, 119, 180),), _field("y")),
        _Series(
            "/reference/y_d", ("y_d",), (_TRUTH,), lambda d, rows: _get(d, "reference")[rows, 0]
        ),
        _Series(
            "/tracking/error",
            ("y_d - x1 (true)", "y_d - y (measured)"),
            ((214, 39, 40), (255, 127, 14)),
            _tracking_error,
        ),
        _Series("/truth/x", tuple(f"x{i}" for i in states), colors, _field("x_true")),
    ]
    for group, columns in _groups(signals).items():
        series.append(
            _Series(
                f"/controller/{group}",
                tuple(signals[c].series for c in columns),
                tuple(_color(k) for k in range(len(columns))),
                _columns(columns),
                step=all(signals[c].step for c in columns),
            )
        )
    estimated = _state_estimate_columns(rho, signals)
    if estimated:
        series.append(
            _Series(
                "/estimation/state_error",
                tuple(f"x{j + 1} - {signals[c].series}" for j, c in estimated),
                tuple(_color(j) for j, _ in estimated),
                _state_error(estimated),
            )
        )
    series += [
        _Series("/disturbance/d", ("d",), ((140, 86, 75),), _field("disturbance")),
        _Series("/truth/f", ("f (true)",), (_TRUTH,), _field("f_true"), at_end=True),
        _Series("/truth/g", ("g (true)",), (_TRUTH,), _field("g_true"), at_end=True),
    ]
    return series


def series_entities(rho: int, signals: Sequence[Signal]) -> dict[str, tuple[str, ...]]:
    """Scalar entity path -> its series names, for a run with relative degree `rho`."""
    return {s.entity: s.names for s in _series(rho, signals)}


_LEVELS = {"saturated": rr.TextLogLevel.WARN}


def _title(entity: str) -> str:
    """``/controller/f_estimate`` -> ``F estimate``: a view's name from its group."""
    return entity.rsplit("/", 1)[1].replace("_", " ").capitalize()


def default_blueprint(rho: int, signals: Sequence[Signal]) -> rrb.Blueprint:
    """Viewer layout for a run with relative degree `rho` of a controller with `signals`.

    Returns
    -------
    rrb.Blueprint
        Time series tabs on the left (Tracking: output, reference, tracking and
        estimation errors; States: the truth with the controller's state estimates;
        Control: the control and every other signal group of the controller, the
        disturbance; Estimates: each of the controller's estimates of f and g against
        the truth, if it has any), the ``/scene`` 3D view, event log and config/metrics
        documents on the right.
    """

    def ts(name: str, *contents: str) -> rrb.TimeSeriesView:
        return rrb.TimeSeriesView(name=name, origin="/", contents=list(contents))

    groups = _groups(signals)

    def groups_estimating(prefix: str) -> list[str]:
        return [
            f"/controller/{g}"
            for g, cols in groups.items()
            if any(signals[c].estimates.startswith(prefix) for c in cols)
        ]

    state_groups, f_groups, g_groups = (groups_estimating(q) for q in ("x", "f", "g"))
    placed = set(state_groups) | set(f_groups) | set(g_groups)
    others = [f"/controller/{g}" for g in groups if f"/controller/{g}" not in placed]
    tracking = [
        ts("Tracking", "/plant/y", "/reference/y_d"),
        ts("Tracking error", "/tracking/error"),
    ]
    if _state_estimate_columns(rho, signals):
        tracking.append(ts("Estimation errors", "/estimation/state_error"))
    tabs = [
        rrb.Vertical(*tracking, name="Tracking"),
        rrb.Vertical(
            ts("True state", "/truth/x"),
            *[ts(_title(e), e) for e in state_groups],
            name="States",
        ),
        rrb.Vertical(
            *[ts(_title(e), e) for e in others],
            ts("Disturbance", "/disturbance/d"),
            name="Control",
        ),
    ]
    if f_groups or g_groups:
        tabs.append(
            rrb.Vertical(
                *([ts("f: estimate vs truth", *f_groups, "/truth/f")] if f_groups else []),
                *([ts("g: estimate vs truth", *g_groups, "/truth/g")] if g_groups else []),
                name="Estimates",
            )
        )
    side = rrb.Vertical(
        rrb.Spatial3DView(name="Scene", origin="/scene"),
        rrb.Tabs(
            rrb.TextLogView(name="Events", origin="/events"),
            rrb.TextDocumentView(name="Config", origin="/run/config"),
            rrb.TextDocumentView(name="Metrics", origin="/run/metrics"),
        ),
    )
    return rrb.Blueprint(
        rrb.Horizontal(rrb.Tabs(*tabs), side, column_shares=[3, 2]), collapse_panels=True
    )


def _plain(obj: Any) -> Any:
    """Convert numpy scalars/arrays and mappings into plain Python containers."""
    if isinstance(obj, Mapping):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, list | tuple):
        return [_plain(v) for v in obj]
    if isinstance(obj, Path):
        return str(obj)
    return obj


def _yaml_lines(obj: Any, indent: int) -> list[str]:
    pad = "  " * indent
    if isinstance(obj, dict):
        items = [
            (k if re.fullmatch(r"[A-Za-z_][\w.\-]*", k) else json.dumps(k), v)
            for k, v in obj.items()
        ]
        return [line for k, v in items for line in _yaml_item(f"{pad}{k}:", v, indent)]
    return [line for v in obj for line in _yaml_item(f"{pad}-", v, indent)]


def _yaml_item(head: str, value: Any, indent: int) -> list[str]:
    nested = isinstance(value, dict) or (
        isinstance(value, list) and any(isinstance(v, dict | list) for v in value)
    )
    if nested and value:
        return [head, *_yaml_lines(value, indent + 1)]
    return [f"{head} {json.dumps(value, default=str)}"]


def _to_yaml(config: Mapping[str, Any]) -> str:
    """Block-style YAML whose scalars and flat lists are JSON (valid YAML 1.2)."""
    return "\n".join(_yaml_lines(_plain(config), 0))


def _transitions(flag: np.ndarray, before: bool) -> tuple[np.ndarray, np.ndarray]:
    """Indices where `flag` switches on and off, given its value `before` the first row."""
    change = np.diff(flag.astype(np.int8), prepend=np.int8(before))
    return np.flatnonzero(change > 0), np.flatnonzero(change < 0)


def _entity_name(name: str, index: int, taken: set[str]) -> str:
    base = re.sub(r"[^\w\-]", "_", name) or f"geom_{index}"
    out = base if base not in taken else f"{base}_{index}"
    taken.add(out)
    return out


def _xyzw(quat_wxyz: np.ndarray) -> np.ndarray:
    return np.asarray(quat_wxyz, dtype=np.float64)[..., [1, 2, 3, 0]]


def _durations(t: np.ndarray) -> pa.Array:
    """Simulated times [s] as an Arrow ``duration[ns]`` array."""
    ns = np.round(np.asarray(t, dtype=np.float64) * 1e9).astype(np.int64)
    return pa.Array.from_buffers(pa.duration("ns"), len(ns), [None, pa.py_buffer(ns)])


_INDEX_FIELD = pa.field(
    TIMELINE,
    pa.duration("ns"),
    nullable=False,
    metadata={"rerun:kind": "index", "rerun:index_name": TIMELINE},
)


def _scalar_field(entity: str, width: int) -> pa.Field:
    kind = pa.float64() if width == 1 else pa.list_(pa.float64())
    return pa.field(
        f"{entity}:{_SCALARS.component}",
        kind,
        metadata={
            "rerun:kind": "data",
            "rerun:entity_path": entity,
            "rerun:archetype": _SCALARS.archetype,
            "rerun:component": _SCALARS.component,
            "rerun:component_type": _SCALARS.component_type,
        },
    )


_TRANSFORM = {
    "translation": rr.Transform3D.descriptor_translation(),
    "quaternion": rr.Transform3D.descriptor_quaternion(),
}


def _transform_field(entity: str, part: str) -> pa.Field:
    d = _TRANSFORM[part]
    width = 3 if part == "translation" else 4
    return pa.field(
        f"{entity}:{d.component}",
        pa.list_(pa.float32(), width),
        metadata={
            "rerun:kind": "data",
            "rerun:entity_path": entity,
            "rerun:archetype": d.archetype,
            "rerun:component": d.component,
            "rerun:component_type": d.component_type,
        },
    )


def _vectors(values: np.ndarray) -> pa.Array:
    """(n, k) values as an Arrow ``fixed_size_list<float32, k>`` array (Rerun's Vec3D, Quat)."""
    values = np.ascontiguousarray(values, dtype=np.float32)
    return pa.FixedSizeListArray.from_arrays(pa.array(values.reshape(-1)), values.shape[1])


class Recorder:
    """Stream or save one run to Rerun.

    Parameters
    ----------
    mode : {"file", "spawn", "connect", "off"}
        ``file`` writes `path` (.rrd), ``spawn`` starts a local viewer, ``connect`` sends
        to a running viewer at `address`, ``off`` makes every method a no-op.
    path : str or Path, optional
        Output .rrd file; required for ``mode="file"``.
    address : str, optional
        gRPC URL of the viewer for ``mode="connect"``, scheme ``rerun+http://`` and path
        ``/proxy``; defaults to ``rerun+http://127.0.0.1:9876/proxy``.
    application_id : str
        Rerun application id (runs with the same id share the viewer's blueprint).
    recording_id : str, optional
        Rerun recording id; a fresh UUID by default.
    chunk_s : float
        `update` sends a chunk once the unsent rows span `chunk_s` simulated seconds ...
    max_rate_hz : float or None
        ... and at least ``1 / max_rate_hz`` wall-clock seconds have passed since the last
        chunk (None: no limit). Rows wait for the next chunk; none is dropped.
    flush_timeout_s : float
        How long `finish` waits for a viewer (``spawn``/``connect``) to take the data; if it
        cannot be delivered a warning is issued instead of an error.

    Examples
    --------
    >>> rec = Recorder(mode="file", path="run.rrd")  # doctest: +SKIP
    >>> rec.start(config, rho=2)  # doctest: +SKIP
    >>> rec.log_chunk(result); rec.log_events(result)  # doctest: +SKIP
    >>> rec.finish(metrics)  # doctest: +SKIP
    """

    def __init__(
        self,
        *,
        mode: str = "file",
        path: str | Path | None = None,
        address: str | None = None,
        application_id: str = "rhonn_mj",
        recording_id: str | None = None,
        chunk_s: float = 0.1,
        max_rate_hz: float | None = 30.0,
        flush_timeout_s: float = 30.0,
    ) -> None:
        if mode not in MODES:
            raise ValueError(
                f"recording.mode must be one of {', '.join(map(repr, MODES))}; got {mode!r}"
            )
        if mode == "file" and path is None:
            raise ValueError("recording.path is required when recording.mode is 'file'")
        if chunk_s <= 0:
            raise ValueError(f"recording.chunk_s must be positive; got {chunk_s}")
        if max_rate_hz is not None and max_rate_hz <= 0:
            raise ValueError(f"recording.max_rate_hz must be positive or None; got {max_rate_hz}")
        self.mode = mode
        self.path = None if path is None else Path(path)
        self.address = address or DEFAULT_ADDRESS
        self.application_id = application_id
        self.recording_id = recording_id or str(uuid.uuid4())
        self.chunk_s = float(chunk_s)
        self.min_interval_s = 0.0 if max_rate_hz is None else 1.0 / max_rate_hz
        self.flush_timeout_s = float(flush_timeout_s)
        self.rho: int | None = None
        self.signals: tuple[Signal, ...] = ()
        self._stream: rr.RecordingStream | None = None
        self._series: list[_Series] = []
        self._schemas: dict[bool, pa.Schema] = {}
        self._sent = 0
        self._last_send = -math.inf
        self._scene_sent = 0
        self._scene_entities: list[str] = []
        self._diverged_logged = False
        self._finished = False

    @property
    def enabled(self) -> bool:
        """False for ``mode="off"``."""
        return self.mode != "off"

    @property
    def rows_sent(self) -> int:
        """Time-series rows sent by `update` so far."""
        return self._sent

    def start(
        self,
        config: Mapping[str, Any] | str | None = None,
        *,
        rho: int,
        signals: Sequence[Signal],
        recording_name: str | None = None,
    ) -> None:
        """Open the sink and log the blueprint, static styling and the run configuration.

        Parameters
        ----------
        config : mapping or str, optional
            Resolved run configuration, logged as YAML at ``/run/config``; a string is
            taken to be YAML already (e.g. ``OmegaConf.to_yaml(cfg)``).
        rho : int
            Relative degree; sets the series of the per-state entities.
        signals : the controller's signals (the columns of ``outputs``)
        recording_name : str, optional
            Human-readable name shown in the viewer's recording list.
        """
        if not self.enabled:
            return
        if self._stream is not None:
            raise RuntimeError("Recorder.start() was already called")
        self.rho = int(rho)
        self.signals = tuple(signals)
        self._series = _series(self.rho, self.signals)
        stream = rr.RecordingStream(self.application_id, recording_id=self.recording_id)
        blueprint = default_blueprint(self.rho, self.signals)
        if self.mode == "file":
            self.path.parent.mkdir(parents=True, exist_ok=True)
            # written under a temporary name, renamed into place by finish() once read
            # back whole (rhonn_mj.files): a reader never finds a truncated run.rrd
            stream.save(temporary_name(self.path), default_blueprint=blueprint)
        elif self.mode == "spawn":
            stream.spawn(default_blueprint=blueprint)
        else:
            stream.connect_grpc(self.address, default_blueprint=blueprint)
        self._stream = stream
        if recording_name:
            stream.send_recording_name(recording_name)
        for s in self._series:
            style = {"interpolation_mode": "StepAfter"} if s.step else {}
            stream.log(
                s.entity, rr.SeriesLines(names=s.names, colors=s.colors, **style), static=True
            )
        yaml = config.rstrip() if isinstance(config, str) else _to_yaml(config or {})
        text = "```yaml\n" + yaml + "\n```\n"
        stream.log(
            "/run/config", rr.TextDocument(text, media_type=rr.MediaType.MARKDOWN), static=True
        )

    def _require_stream(self) -> rr.RecordingStream:
        if self._stream is None:
            raise RuntimeError("call Recorder.start() before logging")
        return self._stream

    def _schema(self, at_end: bool) -> pa.Schema:
        if at_end not in self._schemas:
            fields = [
                _scalar_field(s.entity, len(s.names)) for s in self._series if s.at_end == at_end
            ]
            self._schemas[at_end] = pa.schema([_INDEX_FIELD, *fields])
        return self._schemas[at_end]

    def log_chunk(
        self,
        data: Any,
        start: int = 0,
        stop: int | None = None,
        *,
        truth_dynamics: bool | None = None,
    ) -> None:
        """Send rows ``[start, stop)`` of every time series in one record batch.

        Parameters
        ----------
        data : Result or mapping of str to ndarray
            A `Result`, or a mapping with the same array field names (e.g. the loop's
            preallocated buffers while it runs).
        start, stop : int
            Row range; `stop` defaults to the number of rows.
        truth_dynamics : bool, optional
            Also send ``/truth/f`` and ``/truth/g`` (from ``f_true``, ``g_true``); by
            default when `data` has them.
        """
        if not self.enabled:
            return
        stream = self._require_stream()
        t = _get(data, "time")
        stop = len(t) if stop is None else stop
        if stop <= start:
            return
        if truth_dynamics is None:
            truth_dynamics = _has(data, "f_true") and _has(data, "g_true")
        self._send(stream, data, slice(start, stop), at_end=False)
        if truth_dynamics:
            self._send(stream, data, slice(start, stop), at_end=True)

    def log_truth_dynamics(self, data: Any, start: int = 0, stop: int | None = None) -> None:
        """Send rows ``[start, stop)`` of the truth f and g (``/truth/f``, ``/truth/g``).

        They are computed after the loop (`MujocoPlant.true_dynamics`), so a streamed run
        sends them at the end.

        Parameters
        ----------
        data : Result or mapping of str to ndarray
            Needs ``time``, ``f_true`` and ``g_true``.
        start, stop : int
            Row range; `stop` defaults to the number of rows.
        """
        if not self.enabled:
            return
        stream = self._require_stream()
        stop = len(_get(data, "time")) if stop is None else stop
        if stop > start:
            self._send(stream, data, slice(start, stop), at_end=True)

    def _send(self, stream: rr.RecordingStream, data: Any, rows: slice, *, at_end: bool) -> None:
        arrays = [_durations(_get(data, "time")[rows])]
        arrays += [
            _scalars(s.read(data, rows), len(s.names)) for s in self._series if s.at_end == at_end
        ]
        batch = pa.RecordBatch.from_arrays(arrays, schema=self._schema(at_end))
        rr.send_record_batch(batch, recording=stream, index=TIMELINE)

    def log_events(
        self,
        data: Any,
        start: int = 0,
        stop: int | None = None,
        *,
        status: str | None = None,
        diverged_at: float | None = None,
    ) -> int:
        """Log the signals' on/off events and divergence found in rows ``[start, stop)``.

        A switch is detected against row ``start - 1``, so logging a run chunk by chunk gives
        the same events as logging it at once. The divergence event is logged once.

        Parameters
        ----------
        data : Result or mapping of str to ndarray
            Needs ``time`` and ``outputs``.
        start, stop : int
            Row range; `stop` defaults to the number of rows.
        status, diverged_at : optional
            Override the run status and divergence time (taken from `data` if it has them).

        Returns
        -------
        int
            Number of events logged.
        """
        if not self.enabled:
            return 0
        stream = self._require_stream()
        t = np.asarray(_get(data, "time"))
        stop = len(t) if stop is None else stop
        first = max(start - 1, 0)
        n = 0
        outputs = _get(data, "outputs")
        for column, signal in enumerate(self.signals):
            if not (signal.on or signal.off):
                continue
            entity, on_text, off_text = f"/events/{signal.group}", signal.on, signal.off
            level = _LEVELS.get(signal.name, rr.TextLogLevel.INFO)
            active = np.asarray(outputs[first:stop, column]) > 0
            on, off = _transitions(active[start - first :], bool(start > 0 and active[0]))
            idx = np.concatenate([on, off])
            if idx.size == 0:
                continue
            order = np.argsort(idx, kind="stable")
            idx = idx[order] + start
            names = [on_text] * len(on) + [off_text] * len(off)
            texts = [f"{names[k]} at t = {t[i]:.6g} s" for k, i in zip(order, idx, strict=True)]
            stream.send_columns(
                entity,
                indexes=[rr.TimeColumn(TIMELINE, duration=t[idx])],
                columns=rr.TextLog.columns(text=texts, level=[level] * len(texts)),
            )
            n += len(texts)
        status = status if status is not None else getattr(data, "status", "ok")
        if diverged_at is None:
            diverged_at = getattr(data, "diverged_at", None)
        if status == "diverged" and not self._diverged_logged:
            last = float(t[stop - 1]) if stop > 0 else 0.0
            when = last if diverged_at is None else float(diverged_at)
            when = when if math.isfinite(when) else last
            stream.send_columns(
                "/events/status",
                indexes=[rr.TimeColumn(TIMELINE, duration=[when])],
                columns=rr.TextLog.columns(
                    text=[f"run diverged at t = {when:.6g} s"], level=[rr.TextLogLevel.CRITICAL]
                ),
            )
            self._diverged_logged = True
            n += 1
        return n

    def update(self, data: Any, stop: int, *, force: bool = False, scene: Any = None) -> bool:
        """Send the rows not yet sent, once a chunk is due (see `chunk_s`, `max_rate_hz`).

        Cheap to call often: until a chunk is due it compares two times.

        Parameters
        ----------
        data : Result or mapping of str to ndarray
            Buffers filled up to row `stop` (the truth f and g are not streamed).
        stop : int
            Number of valid rows.
        force : bool
            Send whatever is pending regardless of `chunk_s` and `max_rate_hz`.
        scene : SceneCapture-like, optional
            Also send its frames not yet sent (see `log_scene_frames`).

        Returns
        -------
        bool
            Whether a chunk was sent.
        """
        if not self.enabled or stop <= self._sent:
            return False
        if not force:
            t = _get(data, "time")
            if t[stop - 1] - t[self._sent] < self.chunk_s:
                return False
            now = time.perf_counter()
            if now - self._last_send < self.min_interval_s:
                return False
            self._last_send = now
        self.log_chunk(data, self._sent, stop, truth_dynamics=False)
        self.log_events(data, self._sent, stop, status="ok")
        if scene is not None:
            self.log_scene_frames(scene)
        self._sent = stop
        return True

    def log_scene(self, geometry: Any, *, plane_extent: float = 5.0) -> None:
        """Log the static scene: every body and visual geom (see `rhonn_mj.plant.scene`).

        Each body becomes ``/scene/<body>`` (its world pose: static for bodies welded to the
        world, else sent per frame by `log_scene_frames`) and each geom
        ``/scene/<body>/<geom>``: its shape and its pose in the body's frame, both static.

        Parameters
        ----------
        geometry : SceneGeometry-like
            Has ``body_names``, ``body_moves``, ``body_pos``, ``body_quat``, ``geom_names``,
            ``geom_body``, ``geom_types`` (box, sphere, capsule, cylinder, ellipsoid, plane,
            mesh), ``geom_size`` (MuJoCo ``geom_size``), ``geom_rgba`` in [0, 1],
            ``geom_pos``, ``geom_quat`` (w, x, y, z) and ``meshes`` (geom name ->
            (vertices, faces)).
        plane_extent : float
            Half-extent of infinite planes (MuJoCo size 0); planes are drawn as thin boxes.
        """
        if not self.enabled:
            return
        stream = self._require_stream()
        g = geometry
        sizes = np.asarray(g.geom_size, dtype=np.float64).reshape(-1, 3)
        colors = np.clip(np.round(np.asarray(g.geom_rgba, dtype=np.float64) * 255), 0, 255)
        colors = colors.astype(np.uint8).reshape(-1, 4)
        meshes = getattr(g, "meshes", None) or {}
        shapes = [  # built first so that a bad geom raises before anything is logged
            self._shape(kind, sizes[i], colors[i], meshes.get(name), plane_extent)
            for i, (name, kind) in enumerate(zip(g.geom_names, g.geom_types, strict=True))
        ]
        stream.log("/scene", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        taken: set[str] = set()
        bodies = [f"/scene/{_entity_name(n, i, taken)}" for i, n in enumerate(g.body_names)]
        pos, quat = np.asarray(g.body_pos), _xyzw(g.body_quat)
        for i, entity in enumerate(bodies):
            if not g.body_moves[i]:
                stream.log(
                    entity, rr.Transform3D(translation=pos[i], quaternion=quat[i]), static=True
                )
        self._scene_entities = [b for b, moves in zip(bodies, g.body_moves, strict=True) if moves]
        taken = set()
        geom_quat = _xyzw(g.geom_quat)
        for i, (name, shape) in enumerate(zip(g.geom_names, shapes, strict=True)):
            entity = f"{bodies[g.geom_body[i]]}/{_entity_name(name, i, taken)}"
            offset = rr.Transform3D(translation=g.geom_pos[i], quaternion=geom_quat[i])
            stream.log(entity, offset, shape, static=True)

    def log_scene_frames(self, scene: Any) -> None:
        """Send the frames of `scene` not yet sent as `Transform3D` columns of moving bodies.

        Parameters
        ----------
        scene : SceneCapture-like
            Has ``times`` (F,), ``positions`` (F, M, 3), ``quaternions`` (F, M, 4; w, x, y,
            z) for the moving bodies, in the order of `log_scene`'s moving bodies, and
            ``count``, the number of valid frames.
        """
        if not self.enabled:
            return
        stream = self._require_stream()
        start, stop = self._scene_sent, scene.count
        if stop <= start:
            return
        rows = slice(start, stop)
        arrays, fields = [_durations(scene.times[rows])], [_INDEX_FIELD]
        quat = _xyzw(scene.quaternions[rows])
        for j, entity in enumerate(self._scene_entities):
            arrays += [_vectors(scene.positions[rows, j]), _vectors(quat[:, j])]
            fields += [
                _transform_field(entity, "translation"),
                _transform_field(entity, "quaternion"),
            ]
        if self._scene_entities:
            batch = pa.RecordBatch.from_arrays(arrays, schema=pa.schema(fields))
            rr.send_record_batch(batch, recording=stream, index=TIMELINE)
        self._scene_sent = stop

    @staticmethod
    def _shape(kind: str, size: np.ndarray, color: np.ndarray, mesh: Any, plane_extent: float):
        solid = rr.components.FillMode.Solid
        if kind == "box":
            return rr.Boxes3D(half_sizes=[size], colors=[color], fill_mode=solid)
        if kind in ("sphere", "ellipsoid"):
            radii = np.full(3, size[0]) if kind == "sphere" else size
            return rr.Ellipsoids3D(half_sizes=[radii], colors=[color], fill_mode=solid)
        if kind == "capsule":
            return rr.Capsules3D(
                lengths=[2 * size[1]],
                radii=[size[0]],
                translations=[[0.0, 0.0, -size[1]]],
                colors=[color],
                fill_mode=solid,
            )
        if kind == "cylinder":
            return rr.Cylinders3D(
                lengths=[2 * size[1]], radii=[size[0]], colors=[color], fill_mode=solid
            )
        if kind == "plane":  # a large thin box whose top face is the plane
            hx, hy = (s if s > 0 else plane_extent for s in size[:2])
            thick = 0.005
            return rr.Boxes3D(
                half_sizes=[[hx, hy, thick]],
                centers=[[0.0, 0.0, -thick]],
                colors=[color],
                fill_mode=solid,
            )
        if kind == "mesh":
            if mesh is None:
                raise ValueError("mesh geoms need their (vertices, faces) in `meshes`")
            vertices, faces = mesh
            return rr.Mesh3D(
                vertex_positions=np.asarray(vertices, dtype=np.float32),
                triangle_indices=np.asarray(faces, dtype=np.uint32),
                albedo_factor=color,
            )
        raise ValueError(f"unsupported geom type {kind!r}")

    def finish(self, metrics: Mapping[str, Any] | None = None) -> Path | None:
        """Log the metrics as JSON at ``/run/metrics``, flush and close the sink.

        Parameters
        ----------
        metrics : mapping, optional
            Scalar metrics of the run.

        Returns
        -------
        Path or None
            The .rrd file for ``mode="file"``, else None.
        """
        if not self.enabled:
            return None
        if self._finished:
            return self.path if self.mode == "file" else None
        stream = self._require_stream()
        text = json.dumps(_plain(metrics or {}), indent=2, default=str)
        stream.log("/run/metrics", rr.TextDocument(text, media_type=rr.MediaType.TEXT), static=True)
        self._finished = True
        if self.mode == "file":
            # Flushes the batcher, writes the footer and closes the file; faster than an
            # explicit `flush()` first, and the file is complete when this returns.
            stream.disconnect()
            partial = temporary_name(self.path)
            try:  # Rerun's writer reports a full disk only in its log: read it back
                for _ in RrdReader(partial).stream():
                    pass
            except Exception as exc:
                partial.unlink(missing_ok=True)
                raise OSError(
                    f"{self.path}: the recording could not be written whole: {exc}"
                ) from exc
            except BaseException:  # Ctrl-C, SIGTERM: no partial file left behind
                partial.unlink(missing_ok=True)
                raise
            os.replace(partial, self.path)
            return self.path
        try:
            stream.flush(timeout_sec=self.flush_timeout_s)
        except RuntimeError as err:  # no viewer listening: keep the run, lose the recording
            warnings.warn(f"Rerun {self.mode} recording was not delivered: {err}", stacklevel=2)
        return None

    def abort(self) -> None:
        """Close the sink without finishing: in file mode the partial recording is
        removed (an interrupted or failed write leaves no ``.partial`` file)."""
        stream, self._stream = self._stream, None
        self._finished = True
        if stream is not None:
            with contextlib.suppress(Exception):
                stream.disconnect()
        if self.mode == "file" and self.path is not None:
            temporary_name(self.path).unlink(missing_ok=True)

    def __enter__(self) -> Recorder:
        return self

    def __exit__(self, *exc: object) -> None:
        if self._stream is not None:
            self.finish()


def _scalars(values: np.ndarray, width: int) -> pa.Array:
    """One row per control step of `width` scalars: a float64 or a list<float64> array."""
    values = np.ascontiguousarray(values, dtype=np.float64)
    if width == 1:
        return pa.array(values.reshape(-1))
    offsets = np.arange(0, values.size + 1, width, dtype=np.int32)
    return pa.ListArray.from_arrays(pa.array(offsets), pa.array(values.reshape(-1)))


def record(
    result: Any,
    *,
    config: Mapping[str, Any] | str | None = None,
    metrics: Mapping[str, Any] | None = None,
    mode: str = "file",
    path: str | Path | None = None,
    address: str | None = None,
    application_id: str = "rhonn_mj",
    recording_id: str | None = None,
    recording_name: str | None = None,
    scene: Any = None,
) -> Path | None:
    """Record a finished run in one go (time series, events, config, metrics, scene).

    Parameters
    ----------
    result : Result
        The finished run.
    config : mapping or str, optional
        Logged as YAML at ``/run/config`` (see `Recorder.start`).
    metrics : mapping, optional
        Logged as JSON at ``/run/metrics``.
    mode, path, address, application_id, recording_id
        See `Recorder`.
    recording_name : str, optional
        See `Recorder.start`.
    scene : SceneCapture-like, optional
        Captured scene: its geometry and frames are logged (see `Recorder.log_scene`).

    Returns
    -------
    Path or None
        The .rrd file for ``mode="file"``, else None.
    """
    rec = Recorder(
        mode=mode,
        path=path,
        address=address,
        application_id=application_id,
        recording_id=recording_id,
    )
    if not rec.enabled:
        return None
    try:
        rec.start(
            config,
            rho=result.relative_degree,
            signals=result.signals,
            recording_name=recording_name,
        )
        rec.log_chunk(result)
        rec.log_events(result)
        if scene is not None:
            rec.log_scene(scene.geometry)
            rec.log_scene_frames(scene)
        return rec.finish(metrics)
    except BaseException:  # an interrupt or a failure mid-write: no partial file stays
        rec.abort()
        raise
