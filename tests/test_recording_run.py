"""Recordings of real runs (experiment.run in file and connect mode) and the 3D scene capture."""

from __future__ import annotations

import json
import socket
import warnings
from pathlib import Path

import mujoco
import numpy as np
import pytest
from recordings import read, temporal_rows, values
from rerun.chunk import RrdReader
from test_experiment import _compose

from rhonn_mj.config import RecordingConfig
from rhonn_mj.plant.mujoco_plant import MujocoPlant
from rhonn_mj.plant.scene import SceneCapture
from rhonn_mj.recording.recorder import series_entities
from rhonn_mj.recording.streaming import StreamingRecording
from rhonn_mj.runners.experiment import build, run
from rhonn_mj.sim.protocols import SATURATED, U
from rhonn_mj.sim.result import Result

SCENE_FPS = RecordingConfig().scene_fps

ROOT = Path(__file__).resolve().parents[1]
ARM = ROOT / "models/single_link_arm/single_link_arm.xml"
HELI = ROOT / "models/heli_yaw_rig/heli_yaw_rig.xml"


@pytest.fixture(scope="module")
def paper_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper_sim2")
    cfg = _compose("experiment=paper_sim2", "sim.duration=1.0", "metrics.t_start=0.5")
    metrics = run(cfg, out_dir=out, quiet=True)
    return out, metrics, read(out / "run.rrd")


def test_every_time_series_has_one_row_per_control_step(paper_run):
    out, metrics, chunks = paper_run
    steps = metrics["control_steps"]
    assert steps == 1000
    result = Result.load_npz(out / "trajectory.npz")
    for entity, names in series_entities(2, result.signals).items():
        assert temporal_rows(chunks[entity]) == steps, entity
        assert len(values(chunks[entity], "Scalars:scalars")) == steps * len(names), entity
    x = np.reshape(values(chunks["/truth/x"], "Scalars:scalars"), (steps, 2))
    np.testing.assert_allclose(x, result.x_true)
    f = values(chunks["/truth/f"], "Scalars:scalars")
    np.testing.assert_allclose(f, result.f_true)
    assert np.isfinite(f).all()


def test_run_metadata_config_metrics_and_events(paper_run):
    out, metrics, chunks = paper_run
    (config,) = values(chunks["/run/config"], "TextDocument:text")
    assert 'name: "paper_sim2"' in config and "supervisor:" in config
    (text,) = values(chunks["/run/metrics"], "TextDocument:text")
    saved = json.loads((out / "metrics.json").read_text())
    # metrics.json, written last, adds the list of the files that exist beside it
    assert saved.pop("outputs") == ["trajectory.npz", "run.rrd"]
    assert json.loads(text) == saved
    result = Result.load_npz(out / "trajectory.npz")
    indicator = result["indicator"]
    switches = int(np.count_nonzero(np.diff((indicator > 0).astype(int))))
    switches += int(indicator[0] > 0)
    assert len(values(chunks["/events/supervisor"], "TextLog:text")) == switches
    assert "/events/status" not in chunks


def test_blueprint_lays_out_the_runs_views(paper_run):
    out, _, _ = paper_run
    reader = RrdReader(out / "run.rrd")
    (blueprint,) = reader.blueprints()
    views = [
        c
        for c in reader.stream(store=blueprint)
        if c.entity_path.startswith("/view/") and c.entity_path.count("/") == 2
    ]
    names = set(values(views, "ViewBlueprint:display_name"))
    assert {
        "Tracking",
        "Estimation errors",
        "Control",
        "f: estimate vs truth",
        "g: estimate vs truth",
        "Scene",
        "Events",
        "Config",
        "Metrics",
    } <= names
    kinds = set(values(views, "ViewBlueprint:class_identifier"))
    assert {"TimeSeries", "3D", "TextLog", "TextDocument"} <= kinds


def test_scene_entities_of_the_arm(paper_run):
    _, _, chunks = paper_run
    (rod,) = [c for c in chunks["/scene/link/link_rod"] if c.is_static]
    assert values([rod], "Capsules3D:radii") == pytest.approx([0.03])
    assert values([rod], "Capsules3D:lengths") == pytest.approx([1.0])
    frames = temporal_rows(chunks["/scene/link"])
    assert frames == int(1.0 * SCENE_FPS) + 1  # t = 0, 0.02, ..., 1.0
    assert temporal_rows(chunks["/scene/base"]) == 0  # welded to the world: static pose
    (housing,) = [c for c in chunks["/scene/base/base_housing"] if c.is_static]
    assert any(n.startswith("Cylinders3D") for n in housing.to_record_batch().schema.names)


def test_diverged_run_is_recorded_up_to_the_divergence(tmp_path):
    cfg = _compose(
        "experiment=paper_sim1",
        "sim.duration=5.0",
        "metrics.t_start=1",
        "controller.gamma1=1e9",  # W1 grows without bound
    )
    metrics = run(cfg, out_dir=tmp_path, quiet=True)
    assert metrics["status"] == "diverged"
    chunks = read(tmp_path / "run.rrd")
    assert temporal_rows(chunks["/plant/y"]) == metrics["control_steps"]
    (event,) = values(chunks["/events/status"], "TextLog:text")
    assert event.startswith("run diverged")


def test_connect_mode_run_streams_to_a_local_server(tmp_path):
    import rerun as rr

    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    server = rr.RecordingStream("rhonn_mj_test_server")
    address = server.serve_grpc(grpc_port=port)
    cfg = _compose(
        "experiment=paper_sim2",
        "sim.duration=0.5",
        "metrics.t_start=0.1",
        "recording=connect",
        f"recording.address={address}",
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a failed delivery would warn
        metrics = run(cfg, out_dir=tmp_path, quiet=True)
    assert metrics["status"] == "ok" and not (tmp_path / "run.rrd").exists()
    server.disconnect()


def _live_recording(setup, path, n, scene, steps_per_frame=None) -> StreamingRecording:
    """A streaming recording of the arm run ``setup`` (n steps) that the worker writes to
    ``path``, with ``scene``."""
    return StreamingRecording(
        recorder=dict(mode="file", path=path, chunk_s=0.1, max_rate_hz=None),
        config={"name": "live"},
        rho=2,
        name="live",
        time=np.arange(n) * 1e-3,
        reference=setup.reference,
        disturbance=setup.disturbance,
        signals=setup.controller.signals,
        scene=scene,
        steps_per_frame=steps_per_frame,
    )


def test_streaming_worker_sends_the_run_in_chunks_as_it_goes(tmp_path):
    """The live path (worker process reading shared memory), saved to a file to inspect."""
    setup = build(
        _compose("experiment=paper_sim2", "sim.duration=2.0", "metrics.t_start=0", "recording=off")
    )
    n = setup.reference.shape[0]
    scene = SceneCapture(setup.plant.model, setup.plant.data, duration=2.0)
    live = _live_recording(setup, tmp_path / "live.rrd", n, scene)
    result = setup.simulate(
        hook=live,
        hook_every=20,
        out=live.out,
    )
    assert live.finish(result, {"status": result.status}) == tmp_path / "live.rrd"
    chunks = read(tmp_path / "live.rrd")
    assert temporal_rows(chunks["/plant/y"]) == n
    y = np.concatenate(
        [
            b.to_record_batch().column("Scalars:scalars").to_numpy(zero_copy_only=False)
            for b in chunks["/plant/y"]
            if not b.is_static
        ]
    )
    np.testing.assert_array_equal(np.concatenate(y), result.y)  # the loop's values
    assert temporal_rows(chunks["/truth/f"]) == n  # sent at the end
    assert live.out is None and np.isfinite(result.x_true.sum())  # shared memory released


def _world_poses(scene: SceneCapture, frame: int) -> tuple[np.ndarray, np.ndarray]:
    """Geom world positions and rotation matrices rebuilt from a frame, as the viewer does."""
    g = scene.geometry
    moving = {b: j for j, b in enumerate(np.flatnonzero(g.body_moves))}
    pos, mats = [], []
    for i in range(len(g.geom_names)):
        b = g.geom_body[i]
        if b in moving:
            bpos, bquat = scene.positions[frame, moving[b]], scene.quaternions[frame, moving[b]]
        else:
            bpos, bquat = g.body_pos[b], g.body_quat[b]
        bmat, gmat = np.empty(9), np.empty(9)
        mujoco.mju_quat2Mat(bmat, bquat)
        mujoco.mju_quat2Mat(gmat, g.geom_quat[i])
        bmat, gmat = bmat.reshape(3, 3), gmat.reshape(3, 3)
        pos.append(bpos + bmat @ g.geom_pos[i])
        mats.append(bmat @ gmat)
    return np.array(pos), np.array(mats)


@pytest.mark.parametrize(
    ("mjcf", "actuator", "sensor"),
    [
        (ARM, "shoulder_torque", "shoulder_angle"),
        (HELI, "tail_rotor", "yaw_angle"),
    ],
)
def test_scene_capture_matches_mujoco_geom_poses(mjcf, actuator, sensor):
    plant = MujocoPlant(mjcf, actuator=actuator, sensor=sensor, control_period=1e-3)
    scene = SceneCapture(plant.model, plant.data, duration=1.0, fps=50)
    m, d = plant.model, plant.data
    visual = [i for i in range(m.ngeom) if m.geom_group[i] <= 2]
    assert len(scene.geometry.geom_names) == len(visual)  # collision geoms (group 3) skipped
    scene.capture()
    for _ in range(scene.steps_per_frame(1e-3) * 3):
        plant.actuate(0.7, 0.3)
        plant.advance()
    scene.capture()
    # the plant ends its period with mj_step1: xpos, xquat and geom_xpos in `data` all
    # belong to data.time, the frame's time stamp
    assert scene.count == 2 and scene.times[1] == pytest.approx(d.time)
    pos, mats = _world_poses(scene, 1)
    ids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, n) for n in scene.geometry.geom_names]
    np.testing.assert_allclose(pos, d.geom_xpos[ids], atol=1e-9)
    np.testing.assert_allclose(mats, d.geom_xmat[ids].reshape(-1, 3, 3), atol=1e-9)
    assert not np.allclose(scene.quaternions[0], scene.quaternions[1])  # it moved


def test_scene_colours_come_from_materials_and_meshes_are_extracted():
    xml = """
    <mujoco>
      <asset>
        <material name="red" rgba="1 0 0 1"/>
        <mesh name="tet" vertex="0 0 0  1 0 0  0 1 0  0 0 1"/>
      </asset>
      <worldbody>
        <geom name="floor" type="plane" size="0 0 0.1" rgba="0 1 0 1"/>
        <body name="b">
          <freejoint/>
          <geom name="tet" type="mesh" mesh="tet" material="red"/>
          <geom name="hidden" type="sphere" size="0.1" group="3"/>
        </body>
      </worldbody>
    </mujoco>
    """
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    scene = SceneCapture(m, d, duration=0.1)
    g = scene.geometry
    assert g.geom_names == ["floor", "tet"] and g.geom_types == ["plane", "mesh"]
    np.testing.assert_allclose(g.geom_rgba, [[0, 1, 0, 1], [1, 0, 0, 1]])
    vertices, faces = g.meshes["tet"]
    assert vertices.shape == (4, 3) and faces.shape == (4, 3)
    assert list(g.body_moves) == [False, True]


def test_streaming_worker_keeps_what_it_has_when_the_run_goes_away(tmp_path):
    """No finish() (the control process failed): EOF on its stdin, the worker closes the
    recording with the rows published so far."""
    n = 1000
    live = StreamingRecording(
        recorder=dict(mode="file", path=tmp_path / "cut.rrd", chunk_s=0.1, max_rate_hz=None),
        config={"name": "cut"},
        rho=2,
        name="cut",
        time=np.arange(n) * 1e-3,
        reference=np.zeros((n, 3)),
        disturbance=np.zeros(n),
        signals=(U, SATURATED),
    )
    for array in live.out.values():
        array[:] = 0.5
    live(400)
    live.close()
    assert temporal_rows(read(tmp_path / "cut.rrd")["/plant/y"]) == 400


def test_scene_frames_replayed_after_the_loop_equal_the_hooked_ones(tmp_path):
    """File mode on a one-joint model takes the scene's frames from the recorded angle
    after the loop (no hook in the loop); they are the frames the hook would capture."""
    from rhonn_mj.recording.streaming import FileRecording

    setup = build(
        _compose("experiment=paper_sim2", "sim.duration=1.0", "metrics.t_start=0", "recording=off")
    )
    every = 20
    hooked = SceneCapture(setup.plant.model, setup.plant.data, duration=1.0)
    hooked.capture()
    result = setup.simulate(truth=False, hook=lambda k: hooked.capture(), hook_every=every)
    setup.plant.reset()
    replayed = SceneCapture(setup.plant.model, setup.plant.data, duration=1.0)
    rec = FileRecording(recorder={}, config={}, name="r", scene=replayed, steps_per_frame=every)
    assert not rec.needs_hook
    setup.simulate(truth=False)
    replayed.replay(result.x_true[:, 0], result.time, every)
    assert replayed.count == hooked.count == 51
    n = hooked.count
    np.testing.assert_allclose(replayed.times[:n], hooked.times[:n], atol=1e-12)
    np.testing.assert_array_equal(replayed.positions[:n], hooked.positions[:n])
    np.testing.assert_array_equal(replayed.quaternions[:n], hooked.quaternions[:n])


def _streamed(setup, path, n, *, replay: bool):
    """A streaming recording of ``setup`` (the worker writing ``path``): the hook at every
    frame capturing it (``replay=False``), or every stretch with the worker replaying."""
    setup.plant.reset()  # the scene's first frame is the start pose
    scene = SceneCapture(setup.plant.model, setup.plant.data, duration=n * 1e-3)
    every = scene.steps_per_frame(1e-3)
    live = _live_recording(setup, path, n, scene, steps_per_frame=every if replay else None)
    assert live.hook_every == (8180 if replay else 1)  # a stretch: 409 frames of 20 steps
    result = setup.simulate(hook=live, hook_every=8180 if replay else every, out=live.out)
    live.finish(result, {"status": result.status})
    return read(path), scene


def _temporal(chunks):
    """Every temporal column of an entity's chunks: name -> (times, values) in time order."""
    columns = {}
    for chunk in chunks:
        if chunk.is_static:
            continue
        batch = chunk.to_record_batch()
        times = batch.column("sim_time").cast("int64").to_numpy()
        for name in batch.schema.names:
            if name != "sim_time" and not name.startswith("rerun."):
                old_t, old_v = columns.get(name, ([], []))
                columns[name] = ([*old_t, *times], [*old_v, *batch.column(name).to_pylist()])
    order = {name: np.argsort(t, kind="stable") for name, (t, _) in columns.items()}
    return {
        name: ([t[i] for i in order[name]], [v[i] for i in order[name]])
        for name, (t, v) in columns.items()
    }


def test_streaming_with_the_worker_replaying_the_scene_records_the_same(tmp_path):
    """Connect/spawn mode of a one-joint model: the loop stops every stretch, not every
    frame, and the worker replays the frames; the recording is the same: entities,
    timestamps, values."""
    setup = build(
        _compose("experiment=paper_sim2", "sim.duration=20.0", "metrics.t_start=0", "recording=off")
    )
    n = setup.reference.shape[0]
    hooked, hooked_scene = _streamed(setup, tmp_path / "hooked.rrd", n, replay=False)
    replayed, replayed_scene = _streamed(setup, tmp_path / "replayed.rrd", n, replay=True)
    assert sorted(hooked) == sorted(replayed)
    assert hooked_scene.count == replayed_scene.count == n // 20 + 1
    c = hooked_scene.count
    np.testing.assert_allclose(replayed_scene.times[:c], hooked_scene.times[:c], atol=1e-12)
    np.testing.assert_array_equal(replayed_scene.positions[:c], hooked_scene.positions[:c])
    np.testing.assert_array_equal(replayed_scene.quaternions[:c], hooked_scene.quaternions[:c])
    for entity in hooked:
        assert _temporal(replayed[entity]) == _temporal(hooked[entity]), entity
    moving = [e for e in hooked if e.startswith("/scene/") and _temporal(hooked[e])]
    assert moving  # the scene's moving bodies have their frames in both
    for e in moving:
        assert all(len(t) == c for t, _ in _temporal(replayed[e]).values()), e


@pytest.mark.parametrize("polls", [[2000], [1, 20, 21, 40, 41, 999, 1000, 1500, 2000]])
def test_the_workers_replay_as_rows_arrive_equals_one_replay_after_the_loop(polls):
    """The streaming worker replays a one-joint scene as rows arrive, whatever rows each
    poll sees: the frames are those of one replay after the loop (file mode)."""
    import pickle

    from rhonn_mj.recording.streaming import _Replay, _SceneView

    setup = build(
        _compose("experiment=paper_sim2", "sim.duration=2.0", "metrics.t_start=0", "recording=off")
    )
    setup.plant.reset()
    whole = SceneCapture(setup.plant.model, setup.plant.data, duration=2.0)
    whole.capture()  # the initial pose, as the control process captures it
    copy = pickle.loads(pickle.dumps(whole))  # what the worker gets
    result = setup.simulate(truth=False)
    whole.replay(result.x_true[:, 0], result.time, 20)
    end = (
        whole.times[whole.count - 1],
        whole.positions[whole.count - 1],
        whole.quaternions[whole.count - 1],
    )

    counters = np.array([0.0, 1.0, 1.0])
    view = _SceneView(
        np.empty_like(whole.times),
        np.empty_like(whole.positions),
        np.empty_like(whole.quaternions),
        counters,
    )
    view.times[0], view.positions[0], view.quaternions[0] = (
        whole.times[0],
        whole.positions[0],
        whole.quaternions[0],
    )
    replay = _Replay({"scene": copy, "every": 20}, view, counters)
    for rows in polls:
        replay.extend(result.x_true, result.time, rows)
    replay.extend(result.x_true, result.time, 2000, last=end)
    assert view.count == whole.count == 101
    np.testing.assert_array_equal(view.times[:101], whole.times[:101])
    np.testing.assert_array_equal(view.positions[:101], whole.positions[:101])
    np.testing.assert_array_equal(view.quaternions[:101], whole.quaternions[:101])
