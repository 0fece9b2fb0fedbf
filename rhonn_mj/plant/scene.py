"""The 3D scene of a MuJoCo plant for the recorder: geoms as compiled, body poses over time.

:class:`SceneCapture` reads every visual geom from an ``MjModel`` once (type, size, colour,
mesh data and pose in its body's frame, all as MuJoCo compiled them) and, while the loop
runs, copies the world poses of the bodies that move into preallocated arrays at a
viewer-friendly rate. The recorder rebuilds each geom's world pose as body pose times
geom offset (``geom_xpos = xpos + xmat @ geom_pos``, ``geom_xmat = xmat @ mat(geom_quat)``,
exactly what ``mj_kinematics`` computes), so a frame costs one copy of the moving bodies'
``xpos``/``xquat`` instead of a matrix-to-quaternion conversion per geom.

This module imports mujoco (it is plant-side); :mod:`rhonn_mj.recording.recorder` does not and takes
the plain arrays of :class:`SceneGeometry`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

__all__ = ["GEOM_TYPES", "SceneCapture", "SceneGeometry", "VISUAL_GROUPS"]

#: Recorder name of each MuJoCo geom type the scene can draw.
GEOM_TYPES = {
    mujoco.mjtGeom.mjGEOM_PLANE: "plane",
    mujoco.mjtGeom.mjGEOM_SPHERE: "sphere",
    mujoco.mjtGeom.mjGEOM_CAPSULE: "capsule",
    mujoco.mjtGeom.mjGEOM_ELLIPSOID: "ellipsoid",
    mujoco.mjtGeom.mjGEOM_CYLINDER: "cylinder",
    mujoco.mjtGeom.mjGEOM_BOX: "box",
    mujoco.mjtGeom.mjGEOM_MESH: "mesh",
}

#: Geom groups drawn by default in MuJoCo's viewer; the models keep collision geoms in 3.
VISUAL_GROUPS = (0, 1, 2)


@dataclass
class SceneGeometry:
    """Static description of the scene: bodies and their visual geoms (plain arrays).

    Attributes
    ----------
    body_names : list of str, length B
        Bodies that carry at least one visual geom.
    body_moves : (B,) bool
        False for bodies welded to the world (their pose is logged once).
    body_pos, body_quat : (B, 3), (B, 4)
        World pose of every body at capture start (quaternions w, x, y, z).
    geom_names : list of str, length G
    geom_body : (G,) int, index into `body_names`
    geom_types : list of str, length G, see :data:`GEOM_TYPES`
    geom_size : (G, 3) MuJoCo ``geom_size``
    geom_rgba : (G, 4) colour in [0, 1] (the material's if the geom has one)
    geom_pos, geom_quat : (G, 3), (G, 4)
        Pose of each geom in its body's frame (``model.geom_pos``, ``model.geom_quat``).
    meshes : dict of str to (vertices (V, 3), faces (T, 3))
        Mesh data by geom name, for mesh geoms.
    """

    body_names: list[str]
    body_moves: np.ndarray
    body_pos: np.ndarray
    body_quat: np.ndarray
    geom_names: list[str]
    geom_body: np.ndarray
    geom_types: list[str]
    geom_size: np.ndarray
    geom_rgba: np.ndarray
    geom_pos: np.ndarray
    geom_quat: np.ndarray
    meshes: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)


def _name(model: mujoco.MjModel, obj: mujoco.mjtObj, index: int, prefix: str) -> str:
    return mujoco.mj_id2name(model, obj, index) or f"{prefix}_{index}"


class SceneCapture:
    """Visual geoms of a model and the moving bodies' world poses at `fps` frames per second.

    Parameters
    ----------
    model : mujoco.MjModel
    data : mujoco.MjData
        The simulation's data; :meth:`capture` reads its ``xpos``, ``xquat`` and ``time``.
    duration : float
        Simulated seconds to capture; sizes the preallocated frame arrays.
    fps : float
        Frames per simulated second.
    groups : sequence of int
        Geom groups taken as visual (:data:`VISUAL_GROUPS` by default).

    Attributes
    ----------
    geometry : SceneGeometry
    times : (F,) ndarray
        Frame times [s]; rows ``[0, count)`` are valid.
    positions, quaternions : (F, M, 3), (F, M, 4) ndarray
        World pose of the M moving bodies (``geometry.body_moves``) in every frame.
    count : int
        Number of frames captured.

    Examples
    --------
    >>> scene = SceneCapture(plant.model, plant.data, duration=20.0)  # doctest: +SKIP
    >>> scene.capture()  # after every 1 / fps simulated seconds  # doctest: +SKIP
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        *,
        duration: float,
        fps: float = 50.0,
        groups: tuple[int, ...] = VISUAL_GROUPS,
    ) -> None:
        if not fps > 0:
            raise ValueError(f"scene fps must be positive; got {fps}")
        self.model, self.data, self.fps = model, data, float(fps)
        self._timestep = float(model.opt.timestep)
        self.geometry = self._geometry(model, data, groups)
        self._moving = np.flatnonzero(self.geometry.body_moves)
        self._body_ids = np.array(
            [
                mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, n)
                for n in self.geometry.body_names
            ],
            dtype=np.intp,
        )[self._moving]
        capacity = int(np.ceil(duration * fps)) + 2
        self.times = np.empty(capacity)
        self.positions = np.empty((capacity, self._moving.size, 3))
        self.quaternions = np.empty((capacity, self._moving.size, 4))
        self.count = 0

    @staticmethod
    def _geometry(model: mujoco.MjModel, data: mujoco.MjData, groups) -> SceneGeometry:
        mujoco.mj_kinematics(model, data)  # world poses of the current qpos
        geoms = [
            g
            for g in range(model.ngeom)
            if model.geom_group[g] in groups
            and int(model.geom_type[g]) in GEOM_TYPES
            and model.geom_rgba[g, 3] > 0
        ]
        bodies = sorted({int(model.geom_bodyid[g]) for g in geoms})
        body_index = {b: i for i, b in enumerate(bodies)}
        rgba = model.geom_rgba[geoms].copy()
        matid = model.geom_matid[geoms]
        rgba[matid >= 0] = model.mat_rgba[matid[matid >= 0]]
        meshes = {}
        names = [_name(model, mujoco.mjtObj.mjOBJ_GEOM, g, "geom") for g in geoms]
        for name, g in zip(names, geoms, strict=True):
            if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH:
                m = model.geom_dataid[g]
                v0, nv = model.mesh_vertadr[m], model.mesh_vertnum[m]
                f0, nf = model.mesh_faceadr[m], model.mesh_facenum[m]
                meshes[name] = (
                    model.mesh_vert[v0 : v0 + nv].copy(),
                    model.mesh_face[f0 : f0 + nf].copy(),
                )
        return SceneGeometry(
            body_names=[_name(model, mujoco.mjtObj.mjOBJ_BODY, b, "body") for b in bodies],
            body_moves=np.array([model.body_weldid[b] != 0 for b in bodies], dtype=bool),
            body_pos=data.xpos[bodies].copy(),
            body_quat=data.xquat[bodies].copy(),
            geom_names=names,
            geom_body=np.array(
                [body_index[int(model.geom_bodyid[g])] for g in geoms], dtype=np.intp
            ),
            geom_types=[GEOM_TYPES[int(model.geom_type[g])] for g in geoms],
            geom_size=model.geom_size[geoms].copy(),
            geom_rgba=rgba,
            geom_pos=model.geom_pos[geoms].copy(),
            geom_quat=model.geom_quat[geoms].copy(),
            meshes=meshes,
        )

    def steps_per_frame(self, control_period: float) -> int:
        """Control steps between two frames at `control_period` seconds per step (>= 1)."""
        return max(1, int(round(1.0 / (self.fps * control_period))))

    def capture(self) -> None:
        """Append the moving bodies' current world poses (if time advanced since the last).

        The plant ends each control period with ``mj_step1``, which computes the
        kinematics of the new state, so the poses are those of ``data.time``; the frame is
        stamped with it. Frames beyond the capacity are dropped.
        """
        d, k = self.data, self.count
        t = d.time
        if k >= self.times.size or (k and t <= self.times[k - 1]):
            return
        self.times[k] = t
        self.positions[k] = d.xpos[self._body_ids]
        self.quaternions[k] = d.xquat[self._body_ids]
        self.count = k + 1

    @property
    def replayable(self) -> bool:
        """True if the poses follow from the actuated joint's angle alone (one qpos, no
        mocap body): then :meth:`replay` gives the frames after the loop, and the loop
        needs no hook for them."""
        return self.model.nq == 1 and self.model.nmocap == 0

    def replay(self, q: np.ndarray, times: np.ndarray, every: int) -> None:
        """Append the frames of rows ``every, 2 every, ...`` of a recorded run: the poses
        of ``qpos = q[k]`` (``mj_kinematics`` on a separate MjData, the same kinematics
        as the loop's ``mj_step1``), stamped ``times[k]``; then the simulation's current
        pose (the run's end), as :meth:`capture` after the last step."""
        if not self.replayable:
            raise ValueError("scene replay needs a model whose only state is one qpos")
        probe = mujoco.MjData(self.model)
        for k in range(every, q.shape[0], every):
            n = self.count
            if n >= self.times.size or (n and times[k] <= self.times[n - 1]):
                continue
            probe.qpos[0] = q[k]
            mujoco.mj_kinematics(self.model, probe)
            self.times[n] = times[k]
            self.positions[n] = probe.xpos[self._body_ids]
            self.quaternions[n] = probe.xquat[self._body_ids]
            self.count = n + 1
        self.capture()

    def detach(self) -> None:
        """Give the capture a fresh MjData of its model, at time 0 (:meth:`capture` is
        then a no-op until it is stepped): for a copy sent to another process, which
        replays frames there (:meth:`replay`) without the simulation's data."""
        self.data = mujoco.MjData(self.model)

    def reset(self) -> None:
        """Forget the captured frames."""
        self.count = 0
