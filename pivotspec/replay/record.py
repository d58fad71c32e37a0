"""MCAP recordings of a replay with foxglove-sdk (open the file in Foxglove: docs/replay.md).

One `foxglove.Context` per recording, so parallel trials never share channels. Topics:
  /tf             foxglove.FrameTransforms: world -> part, fingertip and (iiwa) arm links
  /scene          foxglove.SceneUpdate: floor, wall, part, fingertip, force arrows
  /forces         JSON `pivotspec.ContactForces`: planned against measured contact forces [N]
  /knot           JSON `pivotspec.Knot`: the plan's knot at the measured angle
  /judge          JSON `pivotspec.JudgeEvent`: every judged event, and the verdict at the end (kind
                  `as_planned`, `pivoted:<misses>` or `failure:<reason>`)
  /mpc            JSON `pivotspec.Replan`: one message per MPC re-plan (mpc.py), at its measurement time;
                  a trial under MPC only (MPC_TOPIC)
Log times are simulated time (ns from the start of the replay), never the wall clock.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import foxglove
from foxglove.channels import FrameTransformsChannel, SceneUpdateChannel
from foxglove.messages import (
    ArrowPrimitive,
    Color,
    CubePrimitive,
    FrameTransform,
    FrameTransforms,
    Pose,
    Quaternion,
    SceneEntity,
    SceneUpdate,
    SpherePrimitive,
    Timestamp,
    Vector3,
)

from pivotspec.model import Problem
from pivotspec.outputfiles import replace_into, umask_mode

from .judge import ReplayJudge
from .scene import SLAB, ContactSum, PartState, Scene
from .schedule import PlanPoint

TOPICS = {"tf": "/tf", "scene": "/scene", "forces": "/forces", "knot": "/knot", "judge": "/judge"}
MPC_TOPIC = "/mpc"
ARROW_SCALE = 0.02  # arrow length per newton [m/N]


def _vec3(x, y, z) -> Vector3:
    return Vector3(x=float(x), y=float(y), z=float(z))


def _pair() -> dict:
    return {"type": "object", "properties": {"x": {"type": "number"}, "y": {"type": "number"}}}


FORCES_SCHEMA = {
    "title": "pivotspec.ContactForces",
    "type": "object",
    "description": "Contact forces on the part, plan world frame (x from the wall, y up) [N]",
    "properties": {
        "t": {"type": "number"},
        "planned": {
            "type": "object",
            "properties": {"finger": _pair(), "f_nA": {"type": "number"}, "f_nB": {"type": "number"}},
        },
        "measured": {"type": "object", "properties": {"finger": _pair(), "wall": _pair(), "floor": _pair()}},
    },
}
KNOT_SCHEMA = {
    "title": "pivotspec.Knot",
    "type": "object",
    "properties": {
        "t": {"type": "number"},
        "knot": {"type": "number"},
        "theta_deg": {"type": "number"},
        "p_y_plan_mm": {"type": "number"},
    },
}
JUDGE_SCHEMA = {
    "title": "pivotspec.JudgeEvent",
    "type": "object",
    "properties": {
        "kind": {"type": "string"},
        "t": {"type": "number"},
        "theta_deg": {"type": "number"},
        "detail": {"type": "string"},
    },
}

_NUMBER = {"type": ["number", "null"]}
MPC_SCHEMA = {
    "title": "pivotspec.Replan",
    "type": "object",
    "description": "One MPC re-plan: the measured and the re-planned-from state, the solve, and what became of it",
    "properties": {
        "t": {"type": "number"},
        "theta_deg": {"type": "number"},
        "p_y_mm": {"type": "number"},
        "p_y_measured_mm": {"type": "number"},
        "knot": {"type": "integer"},
        "status": {"type": "string"},
        "solve_time": {"type": "number"},
        "iterations": {"type": "integer"},
        "t_plus": _NUMBER,
        "t_minus": _NUMBER,
        "outcome": {
            "type": "string",
            "description": "applied, failed or overrun (the last two keep the previous plan)",
        },
        "effective_at": _NUMBER,
    },
}


def _yaw_quat(dx: float, dz: float) -> Quaternion:
    """Rotation taking +x to the in-plane direction (dx, 0, dz) (a turn about y)."""
    a = math.atan2(-dz, dx)
    return Quaternion(x=0.0, y=math.sin(a / 2), z=0.0, w=math.cos(a / 2))


class Recorder:
    """Logs one trial into an MCAP file at `hz` (simulated time); `mpc`: with the /mpc topic."""

    def __init__(self, path: Path, scene: Scene, finger, prob: Problem, hz: float, mpc: bool = False):
        self.ctx = foxglove.Context()
        path.parent.mkdir(parents=True, exist_ok=True)
        # written beside it and renamed at the end: an interrupted trial leaves no half recording,
        # and a previous one at `path` stays whole until the new one is
        self.path, self.tmp = path, path.with_name(f".{path.name}.{os.getpid()}.tmp")
        self.writer = foxglove.open_mcap(str(self.tmp), allow_overwrite=True, context=self.ctx)
        try:
            self.tf = FrameTransformsChannel(TOPICS["tf"], context=self.ctx)
            self.scene_ch = SceneUpdateChannel(TOPICS["scene"], context=self.ctx)
            self.forces = foxglove.Channel(TOPICS["forces"], schema=FORCES_SCHEMA, context=self.ctx)
            self.knot = foxglove.Channel(TOPICS["knot"], schema=KNOT_SCHEMA, context=self.ctx)
            self.judge_ch = foxglove.Channel(TOPICS["judge"], schema=JUDGE_SCHEMA, context=self.ctx)
            self.mpc = foxglove.Channel(MPC_TOPIC, schema=MPC_SCHEMA, context=self.ctx) if mpc else None
            self.scene, self.finger, self.prob = scene, finger, prob
            self.period = 1.0 / hz
            self.next_t = 0.0
            self.logged_events = 0
            self.last_t = 0.0
            self._log_static()
        except BaseException:
            self.abort()
            raise

    def _entity(self, t: float, frame: str, id: str, **prims) -> SceneEntity:
        return SceneEntity(timestamp=self._stamp(t), frame_id=frame, id=id, frame_locked=True, **prims)

    @staticmethod
    def _stamp(t: float) -> Timestamp:
        ns = _ns(t)
        return Timestamp(ns // 1_000_000_000, ns % 1_000_000_000)

    def _log_static(self) -> None:
        grey, brown = Color(r=0.6, g=0.6, b=0.6, a=1.0), Color(r=0.75, g=0.55, b=0.3, a=1.0)
        g, depth = self.prob.geom, self.scene.depth
        floor = CubePrimitive(
            pose=Pose(position=_vec3(0.5, 0, -SLAB), orientation=Quaternion(w=1.0)),
            size=_vec3(2, 2, 2 * SLAB),
            color=grey,
        )
        wall = CubePrimitive(
            pose=Pose(position=_vec3(-SLAB, 0, 0.5), orientation=Quaternion(w=1.0)),
            size=_vec3(2 * SLAB, 2, 1),
            color=grey,
        )
        part = [
            CubePrimitive(
                pose=Pose(position=_vec3(r.centre[0], 0, r.centre[1]), orientation=Quaternion(w=1.0)),
                size=_vec3(r.length, depth, r.width),
                color=brown,
            )
            for r in g.rects
        ]
        r = self.finger.radius
        tip = SpherePrimitive(
            pose=Pose(position=_vec3(0, 0, 0), orientation=Quaternion(w=1.0)),
            size=_vec3(2 * r, 2 * r, 2 * r),
            color=Color(r=0.2, g=0.4, b=0.9, a=1.0),
        )
        entities = [
            self._entity(0.0, "world", "floor", cubes=[floor]),
            self._entity(0.0, "world", "wall", cubes=[wall]),
            self._entity(0.0, "part", "part", cubes=part),
            self._entity(0.0, "fingertip", "fingertip", spheres=[tip]),
        ]
        self.scene_ch.log(SceneUpdate(entities=entities), log_time=0)

    def log(
        self, t: float, part: PartState, contacts: dict[str, ContactSum], planned: PlanPoint, target, judge: ReplayJudge
    ) -> None:
        """Called every step; writes at the recording rate, and judge events as they occur."""
        ns = _ns(t)
        self.last_t = t
        for ev in judge.events[self.logged_events :]:
            self.judge_ch.log(ev.as_dict(), log_time=ns)
        self.logged_events = len(judge.events)
        if t + 1e-12 < self.next_t:
            return
        self.next_t += self.period
        stamp = self._stamp(t)
        frames = {"part": (part.origin.tolist(), self.scene.bc.getBasePositionAndOrientation(self.scene.part)[1])}
        frames.update(self.finger.frames())
        self.tf.log(
            FrameTransforms(
                transforms=[
                    FrameTransform(
                        timestamp=stamp,
                        parent_frame_id="world",
                        child_frame_id=name,
                        translation=_vec3(*pos),
                        rotation=Quaternion(x=q[0], y=q[1], z=q[2], w=q[3]),
                    )
                    for name, (pos, q) in frames.items()
                ]
            ),
            log_time=ns,
        )
        self.scene_ch.log(SceneUpdate(entities=[self._arrows(t, contacts, planned, target)]), log_time=ns)
        f, w, fl = contacts["finger"].force, contacts["wall"].force, contacts["floor"].force
        self.forces.log(
            {
                "t": t,
                "planned": {
                    "finger": {"x": planned.f_P[0], "y": planned.f_P[1]},
                    "f_nA": planned.f_nA,
                    "f_nB": planned.f_nB,
                },
                "measured": {
                    "finger": {"x": f[0], "y": f[1]},
                    "wall": {"x": w[0], "y": w[1]},
                    "floor": {"x": fl[0], "y": fl[1]},
                },
            },
            log_time=ns,
        )
        self.knot.log(
            {"t": t, "knot": planned.s, "theta_deg": math.degrees(part.theta), "p_y_plan_mm": planned.p_y * 1e3},
            log_time=ns,
        )

    def replan(self, entry: dict) -> None:
        """One MPC re-plan's record (mpc.py), logged at its measurement time."""
        state = entry["state"]
        assert self.mpc is not None  # re-plans come to the recorder of an MPC trial (mpc=True)
        self.mpc.log(
            {
                "t": entry["t"],
                "theta_deg": math.degrees(state["theta"]),
                "p_y_mm": 1e3 * state["p_y"],
                "p_y_measured_mm": 1e3 * entry["p_y_measured"],
                "knot": state["knot"],
                "status": entry["status"],
                "solve_time": entry["solve_time"],
                "iterations": entry["iterations"],
                "t_plus": entry["t_plus"],
                "t_minus": entry["t_minus"],
                "outcome": entry["outcome"],
                "effective_at": entry["effective_at"],
            },
            log_time=_ns(entry["t"]),
        )

    def _arrows(self, t: float, contacts: dict[str, ContactSum], planned: PlanPoint, target) -> SceneEntity:
        """Force arrows at the contacts (measured, and the planned finger force) and the impedance target."""
        colours = {
            "finger": Color(r=0.1, g=0.8, b=0.1, a=1.0),
            "wall": Color(r=0.9, g=0.2, b=0.2, a=1.0),
            "floor": Color(r=0.9, g=0.6, b=0.1, a=1.0),
            "planned": Color(r=1.0, g=1.0, b=1.0, a=0.6),
        }
        arrows = []
        items = [(name, c.points, c.force) for name, c in contacts.items() if c.count]
        if contacts["finger"].count:
            items.append(("planned", contacts["finger"].points, planned.f_P))
        for name, points, (fx, fz) in items:
            length = ARROW_SCALE * math.hypot(fx, fz)
            if length < 1e-6:
                continue
            at = [sum(q[i] for q in points) / len(points) for i in range(3)]
            arrows.append(
                ArrowPrimitive(
                    pose=Pose(position=_vec3(*at), orientation=_yaw_quat(fx, fz)),
                    shaft_length=0.8 * length,
                    shaft_diameter=0.002,
                    head_length=0.2 * length,
                    head_diameter=0.005,
                    color=colours[name],
                )
            )
        d = 0.003
        mark = SpherePrimitive(
            pose=Pose(position=_vec3(*target), orientation=Quaternion(w=1.0)),
            size=_vec3(d, d, d),
            color=colours["planned"],
        )
        return SceneEntity(timestamp=self._stamp(t), frame_id="world", id="forces", arrows=arrows, spheres=[mark])

    def close(self, judge: ReplayJudge) -> None:
        """Log the verdict as a last judge event and finish the file."""
        v = judge.verdict()
        if v["pivoted"]:
            kind = "as_planned" if v["as_planned"] else "pivoted:" + ",".join(v["misses"])
        else:
            kind = f"failure:{v['reason']}"
        self.judge_ch.log(
            {"kind": kind, "t": self.last_t, "theta_deg": v["theta_max_deg"], "detail": "verdict"},
            log_time=_ns(self.last_t),
        )
        self.writer.close()
        try:
            os.chmod(self.tmp, umask_mode(directory=False))
            replace_into(self.tmp, self.path)
        except BaseException:
            self.tmp.unlink(missing_ok=True)
            raise

    def abort(self) -> None:
        """A trial that did not end: close and remove the unfinished file."""
        try:
            self.writer.close()
        finally:
            self.tmp.unlink(missing_ok=True)


def _ns(t: float) -> int:
    """A time [s] as MCAP's integer nanoseconds (a Python float: numpy 1's round keeps a numpy float)."""
    return round(float(t) * 1e9)
