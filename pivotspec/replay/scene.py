"""The PyBullet scene: floor, wall and the part built from the plan's spec (headless, DIRECT).

Frames: the plan's world (x from the wall, y up) is PyBullet's x-z plane; PyBullet y is the part's
depth axis, the finger works on its mid-plane y = 0. The part turns about -y by theta.

Friction per pair (replay-notes): Bullet multiplies the two bodies' coefficients, so the part gets
1.0 and each pair's coefficient goes on the other body (floor mu_B, wall mu_A, fingertip mu_P);
cone friction, no rolling or spinning friction, no restitution, no damping.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from pivotspec.mechanics import G, Geometry

from ._quiet import BulletClient, quiet_fds
from ._quiet import pybullet as p

if TYPE_CHECKING:  # the profile imports the fingers, which build themselves in a Scene
    from .profiles import Engine

SLAB = 0.05  # half thickness of the floor and wall slabs [m]
VISUAL_HALF_DEPTH = 0.15  # the slabs are drawn this deep (each side of y = 0) for rendered frames [m]
# colours of the rendered frames (frames.py); they differ in brightness too, for grayscale prints
COLOURS = {
    "floor": [0.82, 0.82, 0.82, 1],
    "wall": [0.7, 0.7, 0.7, 1],
    "part": [0.72, 0.45, 0.2, 1],
    "finger": [0.15, 0.3, 0.85, 1],
}


@dataclass(frozen=True)
class TrueParams:
    """The simulated part and contacts: what the plan may have got wrong (SI)."""

    mass: float  # [kg]
    com_dx: float  # CoM shift along x_B from the planned CoM [m]
    com_dy: float  # CoM shift along y_B [m]
    mu_wall: float  # mu_A
    mu_floor: float  # mu_B
    mu_finger: float  # mu_P


@dataclass(frozen=True)
class PartState:
    """The measured part: angle theta [rad], body origin B in plan world (x, y) [m], out-of-plane tilt [rad]."""

    theta: float
    B: tuple[float, float]
    tilt: float
    R: np.ndarray  # body -> world rotation (3 x 3, PyBullet axes)
    origin: np.ndarray  # B in PyBullet world (3,)
    omega: float  # dtheta/dt [rad/s]

    def to_body(self, point) -> tuple[float, float]:
        """PyBullet world point -> body (x_B, y_B) [m]."""
        q = self.R.T @ (np.asarray(point) - self.origin)
        return float(q[0]), float(q[2])


@dataclass(frozen=True)
class ContactSum:
    """Contact points between the part and one other body, closer than the judge's distance."""

    count: int
    normal: float  # summed normal force [N]
    force: tuple[float, float]  # total force on the part, plan world (x, y) [N]
    points: tuple[tuple[float, float, float], ...]  # contact points on the part, PyBullet world


def _unit_quaternion_theta(theta: float) -> list[float]:
    """Orientation of the part at angle theta: a turn about -y (x toward z)."""
    return list(p.getQuaternionFromAxisAngle([0, -1, 0], theta))


def make_client(engine: Engine) -> BulletClient:
    """A fresh DIRECT connection with the replay-notes engine settings (deterministic pairs)."""
    with quiet_fds():
        bc = BulletClient(connection_mode=p.DIRECT)
    bc.setGravity(0, 0, G)
    bc.setPhysicsEngineParameter(
        fixedTimeStep=engine.time_step,
        numSolverIterations=engine.solver_iterations,
        deterministicOverlappingPairs=1,
        enableConeFriction=1,
        contactERP=engine.contact_erp,
        contactBreakingThreshold=engine.contact_breaking_threshold,
    )
    return bc


def set_contact_dynamics(bc: BulletClient, body: int, mu: float, link: int = -1) -> None:
    """Pair friction on one body (the part carries 1.0), no rolling/spinning friction, no bounce."""
    bc.changeDynamics(
        body,
        link,
        lateralFriction=mu,
        rollingFriction=0.0,
        spinningFriction=0.0,
        restitution=0.0,
        anisotropicFriction=[1, 1, 1],
        linearDamping=0.0,
        angularDamping=0.0,
        jointDamping=0.0,
    )


def _static_box(bc: BulletClient, half, pos, mu: float, colour: list[float]) -> int:
    """A fixed slab; its visual is only VISUAL_HALF_DEPTH deep (the collision box is 2 m deep),
    so a camera close to the mid-plane sees its face, not its near end (visuals do not collide)."""
    shape = bc.createCollisionShape(p.GEOM_BOX, halfExtents=half)
    visual = bc.createVisualShape(p.GEOM_BOX, halfExtents=[half[0], VISUAL_HALF_DEPTH, half[2]], rgbaColor=colour)
    body = bc.createMultiBody(baseMass=0, baseCollisionShapeIndex=shape, baseVisualShapeIndex=visual, basePosition=pos)
    set_contact_dynamics(bc, body, mu)
    return body


def part_inertia(geom: Geometry, depth: float, mass: float, com: tuple[float, float]) -> list[float]:
    """Principal inertia diagonal [kg m^2] of the rectangles (uniform density) about the CoM, body axes."""
    total = sum(r.area for r in geom.rects)
    I = np.zeros(3)
    for r in geom.rects:
        m, l, w = mass * r.area / total, r.length, r.width
        cx, cz = r.centre[0] - com[0], r.centre[1] - com[1]
        I += m * np.array(
            [(depth**2 + w**2) / 12 + cz**2, (l**2 + w**2) / 12 + cx**2 + cz**2, (l**2 + depth**2) / 12 + cx**2]
        )
    return I.tolist()


class Scene:
    """Floor, wall and part; fingers add their own bodies (`fingers.py`)."""

    def __init__(
        self,
        bc: BulletClient,
        geom: Geometry,
        depth: float,
        true: TrueParams,
        theta0: float = 0.0,
        fixed_part: bool = False,
    ):
        self.bc, self.geom, self.depth, self.true = bc, geom, depth, true
        self.floor = _static_box(bc, [1.0, 1.0, SLAB], [0.5, 0, -SLAB], true.mu_floor, COLOURS["floor"])
        self.wall = _static_box(bc, [SLAB, 1.0, 0.5], [-SLAB, 0, 0.5], true.mu_wall, COLOURS["wall"])
        self.com = (geom.c_x + true.com_dx, geom.c_y + true.com_dy)
        self.part = self._make_part(theta0, fixed_part)
        self._last_theta = theta0

    def _make_part(self, theta0: float, fixed: bool) -> int:
        bc, g = self.bc, self.geom
        halves = [[r.length / 2, self.depth / 2, r.width / 2] for r in g.rects]
        centres = [[r.centre[0], 0.0, r.centre[1]] for r in g.rects]
        shape = bc.createCollisionShapeArray(
            [p.GEOM_BOX] * len(halves), halfExtents=halves, collisionFramePositions=centres
        )
        B = (g.w_wall * math.sin(theta0), 0.0)  # model.md 1.3: B_W = (w s, 0)
        q = _unit_quaternion_theta(theta0)
        body = bc.createMultiBody(
            baseMass=0 if fixed else self.true.mass,
            baseCollisionShapeIndex=shape,
            basePosition=[B[0], 0, B[1]],
            baseOrientation=q,
            baseInertialFramePosition=[self.com[0], 0, self.com[1]],
        )
        set_contact_dynamics(bc, body, 1.0)
        bc.changeVisualShape(body, -1, rgbaColor=COLOURS["part"])  # the visual the renderer derives from the shape
        if not fixed:
            # createMultiBody derives the inertia from the shape about the link frame; set the rectangles' own
            bc.changeDynamics(
                body,
                -1,
                mass=self.true.mass,
                localInertiaDiagonal=part_inertia(g, self.depth, self.true.mass, self.com),
            )
        return body

    def part_state(self) -> PartState:
        """The measured angle, body origin and tilt (from the base's CoM pose)."""
        bc = self.bc
        pos, quat = bc.getBasePositionAndOrientation(self.part)
        R = np.asarray(bc.getMatrixFromQuaternion(quat)).reshape(3, 3)
        origin = np.asarray(pos) - R @ np.array([self.com[0], 0.0, self.com[1]])
        theta = math.atan2(R[2, 0], R[0, 0])
        tilt = math.acos(min(1.0, abs(R[1, 1])))  # the body depth axis against world y
        _, ang = bc.getBaseVelocity(self.part)
        return PartState(
            theta=theta, B=(float(origin[0]), float(origin[2])), tilt=tilt, R=R, origin=origin, omega=-float(ang[1])
        )

    def contacts(self, others: dict[str, int], max_distance: float) -> dict[str, ContactSum]:
        """Contacts of the part with each named body closer than `max_distance`, with the force on the part.

        Read from the unfiltered `getContactPoints()`, which lists points in Bullet's storage order
        (A, B): there normalOnB points from B toward A and the friction directions go with it, so the
        force on A is fn n + f1 d1 + f2 d2 and on B its opposite. A query naming the bodies flips
        the normal to the named order but not the friction directions (replay-notes), and the
        storage order changes from scene to scene; tests/replay checks the force balance.
        """
        names = {body: name for name, body in others.items()}
        acc: dict[str, list[Any]] = {
            name: [0, 0.0, 0.0, 0.0, []] for name in others
        }  # count, normal, f_x, f_y [N], points
        for c in self.bc.getContactPoints():
            if c[8] >= max_distance:
                continue
            if c[1] == self.part and c[2] in names:
                name, sign, on_part = names[c[2]], 1.0, c[5]
            elif c[2] == self.part and c[1] in names:
                name, sign, on_part = names[c[1]], -1.0, c[6]
            else:
                continue
            n, d1, d2 = c[7], c[11], c[13]
            a = acc[name]
            a[0] += 1
            a[1] += c[9]
            a[2] += sign * (c[9] * n[0] + c[10] * d1[0] + c[12] * d2[0])
            a[3] += sign * (c[9] * n[2] + c[10] * d1[2] + c[12] * d2[2])
            a[4].append(tuple(on_part))
        return {
            name: ContactSum(count=a[0], normal=a[1], force=(a[2], a[3]), points=tuple(a[4])) for name, a in acc.items()
        }

    def step(self) -> None:
        self.bc.stepSimulation()
