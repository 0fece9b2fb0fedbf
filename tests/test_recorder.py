"""Tests of the Rerun recorder: record synthetic runs to .rrd and read them back."""

from __future__ import annotations

import json
import socket
import warnings
from types import SimpleNamespace

import numpy as np
import pytest
from recordings import read, temporal_rows, values
from rerun.chunk import RrdReader

from rhonn_mj.recording.recorder import Recorder, default_blueprint, record, series_entities
from rhonn_mj.sim.protocols import SATURATED, Signal, U, state_estimates
from rhonn_mj.sim.result import Result

N = 500
RHO = 2
DT = 1e-3
CONFIG = {"plant": {"name": "pendulum", "mass": 1.0}, "controller": {"gains": [1, 2]}, "seed": 3}
METRICS = {"rmse": 0.125, "max_abs_u": np.float64(2.5), "n_steps": np.int64(N)}


#: A RHONN-like controller's signals: control parts, supervisor with events, estimates.
SIGNALS = (
    U,
    SATURATED,
    Signal("u_main", "control"),
    Signal("u_supervisor", "control", label="I* u_s"),
    Signal(
        "indicator",
        "supervisor",
        step=True,
        metric="supervisor_active_fraction",
        on="supervisor on",
        off="supervisor off",
    ),
    Signal("f_hat", "f_estimate", estimates="f"),
    Signal("g_hat", "g_estimate", estimates="g"),
    Signal("w1_norm", "weights", label="|W1|"),
    Signal("w2_norm", "weights", label="|W2|"),
)


def make_result(n: int = N, rho: int = RHO, **kwargs) -> Result:
    """Synthetic run: the supervisor is on for rows [100, 200) and [300, 350), the input
    saturates in rows [150, 180)."""
    t = np.arange(n) * DT
    x_true = np.column_stack([np.sin(t * (i + 1)) for i in range(rho)])
    indicator = np.zeros(n)
    indicator[100:200] = 0.5
    indicator[300:350] = 1.0
    saturated = np.zeros(n)
    saturated[150:180] = 1.0
    signals = SIGNALS + state_estimates(rho)
    columns = [np.tanh(t), saturated, t, indicator * 2, indicator, t, 1 + t, t, 2 * t]
    return Result(
        time=t,
        y=x_true[:, 0],
        reference=np.column_stack([np.cos(t)] * (rho + 1)),
        x_true=x_true,
        f_true=t,
        g_true=1 + t,
        disturbance=0.1 * t,
        signals=signals,
        outputs=np.column_stack([*columns, 0.9 * x_true]),
        controller="rhonn",
        **kwargs,
    )


def log_times(chunks) -> list[float]:
    """``sim_time`` of every temporal row, in seconds."""
    ns = [
        c.to_record_batch().column("sim_time").cast("int64").to_pylist()
        for c in chunks
        if not c.is_static
    ]
    return [v * 1e-9 for part in ns for v in part]


@pytest.fixture
def recorded(tmp_path):
    path = record(make_result(), config=CONFIG, metrics=METRICS, path=tmp_path / "run.rrd")
    return path, read(path)


def test_record_writes_expected_entities(recorded):
    path, chunks = recorded
    assert path.is_file()
    widths = {
        "/plant/y": 1,
        "/reference/y_d": 1,
        "/tracking/error": 2,
        "/truth/x": RHO,
        "/controller/control": 3,
        "/controller/saturation": 1,
        "/controller/supervisor": 1,
        "/controller/f_estimate": 1,
        "/controller/g_estimate": 1,
        "/controller/weights": 2,
        "/controller/observer": RHO,
        "/estimation/state_error": RHO,
        "/disturbance/d": 1,
        "/truth/f": 1,
        "/truth/g": 1,
    }
    assert {e: len(n) for e, n in series_entities(RHO, make_result().signals).items()} == widths
    for entity, width in widths.items():
        assert temporal_rows(chunks[entity]) == N, entity
        assert len(values(chunks[entity], "Scalars:scalars")) == N * width, entity
        (style,) = [c for c in chunks[entity] if c.is_static]
        assert len(values([style], "SeriesLines:names")) == width, entity
    times = log_times(chunks["/plant/y"])
    np.testing.assert_allclose(times, make_result().time, atol=1e-9)


def test_scalar_values_round_trip(recorded):
    _, chunks = recorded
    res = make_result()
    error = np.reshape(values(chunks["/estimation/state_error"], "Scalars:scalars"), (N, RHO))
    np.testing.assert_allclose(error, res.observer_error)
    tracking = np.reshape(values(chunks["/tracking/error"], "Scalars:scalars"), (N, 2))
    np.testing.assert_allclose(tracking[:, 0], res.tracking_error)
    np.testing.assert_allclose(tracking[:, 1], res.measured_tracking_error)
    saturation = values(chunks["/controller/saturation"], "Scalars:scalars")
    np.testing.assert_array_equal(saturation, res.saturated.astype(float))
    np.testing.assert_allclose(values(chunks["/truth/g"], "Scalars:scalars"), res.g_true)
    (names,) = [
        values([c], "SeriesLines:names") for c in chunks["/controller/control"] if c.is_static
    ]
    assert names == ["u", "u_main", "I* u_s"]


def test_config_and_metrics_documents(recorded):
    _, chunks = recorded
    (config,) = values(chunks["/run/config"], "TextDocument:text")
    assert "pendulum" in config and "gains: [1, 2]" in config
    yaml = pytest.importorskip("yaml")
    assert yaml.safe_load(config.strip().removeprefix("```yaml").removesuffix("```")) == CONFIG
    (metrics,) = values(chunks["/run/metrics"], "TextDocument:text")
    assert json.loads(metrics) == {"rmse": 0.125, "max_abs_u": 2.5, "n_steps": N}
    assert all(c.is_static for c in chunks["/run/config"] + chunks["/run/metrics"])


def test_yaml_string_config_is_logged_verbatim(tmp_path):
    text = "plant:\n  name: arm\nseed: 1\n"  # what OmegaConf.to_yaml returns
    chunks = read(record(make_result(), config=text, path=tmp_path / "s.rrd"))
    (config,) = values(chunks["/run/config"], "TextDocument:text")
    assert config == "```yaml\nplant:\n  name: arm\nseed: 1\n```\n"


def test_supervisor_and_saturation_events(recorded):
    _, chunks = recorded
    supervisor = values(chunks["/events/supervisor"], "TextLog:text")
    assert [s.split(" at ")[0] for s in supervisor] == ["supervisor on", "supervisor off"] * 2
    np.testing.assert_allclose(
        log_times(chunks["/events/supervisor"]), np.array([100, 200, 300, 350]) * DT, atol=1e-9
    )
    saturation = values(chunks["/events/saturation"], "TextLog:text")
    assert [s.split(" at ")[0] for s in saturation] == ["saturation start", "saturation end"]
    np.testing.assert_allclose(log_times(chunks["/events/saturation"]), [0.15, 0.18], atol=1e-9)
    assert "/events/status" not in chunks


def test_diverged_run_logs_divergence_event(tmp_path):
    res = make_result(status="diverged", diverged_at=0.4)
    chunks = read(record(res, path=tmp_path / "div.rrd"))
    (event,) = values(chunks["/events/status"], "TextLog:text")
    assert "diverged" in event
    assert values(chunks["/events/status"], "TextLog:level") == ["CRITICAL"]
    np.testing.assert_allclose(log_times(chunks["/events/status"]), [0.4], atol=1e-9)


def test_blueprint_is_stored_in_the_same_file(recorded):
    path, _ = recorded
    reader = RrdReader(path)
    (recording,) = reader.recordings()
    (blueprint,) = reader.blueprints()
    assert recording.application_id == blueprint.application_id == "rhonn_mj"
    assert blueprint.kind == "blueprint"
    views = [
        chunk
        for chunk in reader.stream(store=blueprint)
        if chunk.entity_path.startswith("/view/") and chunk.entity_path.count("/") == 2
    ]
    kinds = set(values(views, "ViewBlueprint:class_identifier"))
    assert {"TimeSeries", "3D", "TextLog", "TextDocument"} <= kinds
    origins = set(values(views, "ViewBlueprint:space_origin"))
    assert {"/scene", "/events", "/run/config", "/run/metrics"} <= origins


def test_off_mode_writes_no_file(tmp_path):
    path = tmp_path / "off.rrd"
    assert record(make_result(), mode="off", path=path) is None
    rec = Recorder(mode="off", path=path)
    rec.start(CONFIG, rho=RHO, signals=make_result().signals)
    rec.log_chunk(make_result())
    assert rec.log_events(make_result()) == 0
    assert rec.finish(METRICS) is None
    assert list(tmp_path.iterdir()) == []


def test_invalid_mode_raises():
    with pytest.raises(ValueError, match=r"recording\.mode.*'file'.*'off'"):
        Recorder(mode="disk", path="x.rrd")
    with pytest.raises(ValueError, match=r"recording\.path"):
        Recorder(mode="file")


def test_streamed_chunks_match_one_shot_record(tmp_path):
    res = make_result()
    rec = Recorder(mode="file", path=tmp_path / "stream.rrd", chunk_s=0.1, max_rate_hz=None)
    rec.start(CONFIG, rho=RHO, signals=make_result().signals)
    # the loop streams its preallocated buffers, not a Result
    keys = ("time", "y", "reference", "x_true", "disturbance", "outputs")
    buffers = {key: getattr(res, key) for key in keys}
    sent = [rec.update(buffers, n) for n in range(1, N + 1)]
    rec.update(buffers, N, force=True)
    rec.finish(METRICS)
    assert 4 <= sum(sent) <= 5  # 0.5 s of data in chunks of 0.1 s
    chunks = read(tmp_path / "stream.rrd")
    assert temporal_rows(chunks["/tracking/error"]) == N
    assert temporal_rows(chunks["/truth/f"]) == 0  # computed after the loop: not streamed
    np.testing.assert_allclose(
        log_times(chunks["/events/supervisor"]), np.array([100, 200, 300, 350]) * DT, atol=1e-9
    )
    assert len(values(chunks["/events/saturation"], "TextLog:text")) == 2


def test_recorders_in_one_process_do_not_mix(tmp_path):
    record(make_result(n=200), path=tmp_path / "a.rrd", recording_id="a")
    record(make_result(n=300), path=tmp_path / "b.rrd", recording_id="b")
    for name, n in (("a", 200), ("b", 300)):
        (entry,) = RrdReader(tmp_path / f"{name}.rrd").recordings()
        assert entry.recording_id == name
        assert temporal_rows(read(tmp_path / f"{name}.rrd")["/plant/y"]) == n


def _geometry(types, names, moves):
    """A SceneGeometry-like object: one body per geom."""
    g = len(types)
    return SimpleNamespace(
        body_names=[f"b{i}" for i in range(g)],
        body_moves=np.array(moves),
        body_pos=np.arange(g * 3.0).reshape(g, 3),
        body_quat=np.tile([1.0, 0, 0, 0], (g, 1)),
        geom_names=names,
        geom_body=np.arange(g),
        geom_types=types,
        geom_size=np.full((g, 3), 0.1),
        geom_rgba=np.full((g, 4), 1.0),
        geom_pos=np.tile([0.0, 0.0, 0.5], (g, 1)),
        geom_quat=np.tile([0.5, 0.5, 0.5, 0.5], (g, 1)),
        meshes={"m": (np.eye(3), np.array([[0, 1, 2]]))},
    )


def test_log_scene_static_shapes_and_transform_columns(tmp_path):
    types = ["box", "sphere", "capsule", "cylinder", "ellipsoid", "plane", "mesh"]
    names = ["base", "ball", "", "pole/1", "ell", "floor", "m"]
    moves = [True, True, True, False, False, False, True]
    frames = 4
    rng = np.random.default_rng(0)
    scene = SimpleNamespace(
        times=np.arange(frames) * 0.02,
        positions=rng.random((frames, sum(moves), 3)),
        quaternions=np.tile([0.5, 0.1, 0.2, 0.3], (frames, sum(moves), 1)),
        count=frames,
    )
    rec = Recorder(mode="file", path=tmp_path / "scene.rrd")
    rec.start(rho=1, signals=make_result(rho=1).signals)
    rec.log_scene(_geometry(types, names, moves))
    rec.log_scene_frames(scene)
    rec.finish()
    chunks = read(tmp_path / "scene.rrd")
    archetypes = {
        "base": "Boxes3D",
        "ball": "Ellipsoids3D",
        "geom_2": "Capsules3D",
        "pole_1": "Cylinders3D",
        "ell": "Ellipsoids3D",
        "floor": "Boxes3D",
        "m": "Mesh3D",
    }
    moving = 0
    for i, (name, archetype) in enumerate(archetypes.items()):
        (static,) = [c for c in chunks[f"/scene/b{i}/{name}"] if c.is_static]
        assert any(n.startswith(archetype) for n in static.to_record_batch().schema.names)
        np.testing.assert_allclose(values([static], "Transform3D:translation"), [[0, 0, 0.5]])
        np.testing.assert_allclose(
            values([static], "Transform3D:quaternion"), [[0.5, 0.5, 0.5, 0.5]]
        )
        body = chunks[f"/scene/b{i}"]
        if moves[i]:
            assert temporal_rows(body) == frames and not any(c.is_static for c in body)
            np.testing.assert_allclose(
                values(body, "Transform3D:translation"), scene.positions[:, moving], rtol=1e-6
            )
            np.testing.assert_allclose(
                values(body, "Transform3D:quaternion"),
                np.tile([0.1, 0.2, 0.3, 0.5], (frames, 1)),
                rtol=1e-6,
            )
            np.testing.assert_allclose(log_times(body), scene.times, atol=1e-9)
            moving += 1
        else:
            assert temporal_rows(body) == 0
            np.testing.assert_allclose(
                values(body, "Transform3D:translation"), [np.arange(3.0) + 3 * i]
            )
    (capsule,) = [c for c in chunks["/scene/b2/geom_2"] if c.is_static]
    assert values([capsule], "Capsules3D:lengths") == pytest.approx([0.2])
    np.testing.assert_allclose(values([capsule], "Capsules3D:translations"), [[0, 0, -0.1]])
    (floor,) = [c for c in chunks["/scene/b5/floor"] if c.is_static]
    np.testing.assert_allclose(
        values([floor], "Boxes3D:half_sizes"), [[0.1, 0.1, 0.005]], rtol=1e-6
    )
    rec2 = Recorder(mode="file", path=tmp_path / "bad.rrd")
    rec2.start(rho=1, signals=make_result(rho=1).signals)
    with pytest.raises(ValueError, match="unsupported geom type"):
        rec2.log_scene(_geometry(["hfield"], ["h"], [False]))
    rec2.finish()


@pytest.mark.parametrize("rho", [1, 3])
def test_default_blueprint_builds_for_any_relative_degree(rho):
    assert default_blueprint(rho, make_result(rho=rho).signals) is not None


def test_connect_mode_streams_to_a_grpc_server():
    import rerun as rr

    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    server = rr.RecordingStream("rhonn_mj_test_server")
    address = server.serve_grpc(grpc_port=port)
    rec = Recorder(mode="connect", address=address, chunk_s=0.05)
    rec.start(CONFIG, rho=RHO, signals=make_result().signals)
    res = make_result()
    for n in range(1, N + 1):
        rec.update(res, n)
    rec.update(res, N, force=True)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a failed delivery would warn
        assert rec.finish(METRICS) is None
