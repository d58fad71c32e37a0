"""The scene's friction is each pair's configured coefficient, measured by sliding tests, and the
contact forces it reports balance gravity (the sign convention of Bullet's friction directions)."""

from __future__ import annotations

import numpy as np
import pytest

from pivotspec.mechanics import G, box_geometry
from pivotspec.replay import load_replay_profile
from pivotspec.replay.fingers.floating import FloatingFinger
from pivotspec.replay.scene import Scene, TrueParams, make_client, set_contact_dynamics

GEOM = box_geometry(0.084, 0.02)
DEPTH = 0.084
MASS = 0.14
MU = {"wall": 0.25, "floor": 0.35, "finger": 0.6}  # distinct, so a swapped pair would show


@pytest.fixture
def scene():
    profile = load_replay_profile("default")
    bc = make_client(profile.engine)
    s = Scene(bc, GEOM, DEPTH, TrueParams(MASS, 0.0, 0.0, MU["wall"], MU["floor"], MU["finger"]))
    yield s, profile
    bc.disconnect()


def _slide(bc, body, push, at_contact: list[float], steps=(200, 200)) -> float:
    """mu = (F - m a) / (m g) from the acceleration along `push` while the part slides; the push acts
    in the contact plane (`at_contact`: which coordinates of the CoM to replace), so it cannot tip the part."""

    def point():
        com = list(bc.getBasePositionAndOrientation(body)[0])
        return [c if a is None else a for c, a in zip(com, at_contact)]

    axis = int(np.argmax(np.abs(push)))
    v = []
    for n in steps:
        for _ in range(n):
            bc.applyExternalForce(body, -1, list(push), point(), bc.WORLD_FRAME)
            bc.stepSimulation()
        v.append(bc.getBaseVelocity(body)[0][axis])
    a = (v[1] - v[0]) / (steps[1] * 0.001)
    assert v[0] > 0.05, "the part must be sliding during the measurement"
    return (abs(push[axis]) - MASS * a) / (MASS * abs(G))


def test_floor_friction_is_the_pair_coefficient(scene):
    s, _ = scene
    mu = _slide(s.bc, s.part, [2.0 * MU["floor"] * MASS * abs(G), 0, 0], [None, None, 0.0])
    assert mu == pytest.approx(MU["floor"], rel=0.01)


def test_wall_friction_is_the_pair_coefficient(scene):
    """A flat plate (friction 1.0, like the part) lying on the wall under sideways gravity: the
    part itself would tip over its 20 mm end face."""
    s, _ = scene
    bc = s.bc
    bc.setGravity(G, 0, 0)  # the wall becomes the floor
    shape = bc.createCollisionShape(bc.GEOM_BOX, halfExtents=[0.005, 0.03, 0.03])
    plate = bc.createMultiBody(baseMass=MASS, baseCollisionShapeIndex=shape, basePosition=[0.005, 0.0, 0.2])
    set_contact_dynamics(bc, plate, 1.0)
    mu = _slide(bc, plate, [0, 0, 2.0 * MU["wall"] * MASS * abs(G)], [0.0, None, None])
    assert mu == pytest.approx(MU["wall"], rel=0.01)


def test_finger_friction_is_the_pair_coefficient(scene):
    s, profile = scene
    bc = s.bc
    bc.removeBody(s.part)
    s.part = s._make_part(0.0, fixed=True)
    r = profile.fingertip_radius
    finger = FloatingFinger(s, profile, np.array([GEOM.L + r, 0.0, 0.002]))
    f_n, f_t = 1.0, 1.5 * MU["finger"]  # slides about 15 mm up the 20 mm face in 0.1 s
    v = []
    for n in (50, 50):
        for _ in range(n):
            finger.apply(np.array([-f_n, 0.0, f_t]))
            bc.stepSimulation()
        v.append(finger.tip().vel[2])
    a = (v[1] - v[0]) / 0.05
    assert v[0] > 0.05 and finger.tip().pos[2] < GEOM.w_wall
    moving = 2 * profile.section("floating").mass  # the z axis carries the z and y carriages
    assert (f_t - moving * a) / f_n == pytest.approx(MU["finger"], rel=0.01)


def test_contact_forces_balance_gravity_and_the_finger(scene):
    """Part at rest on the floor, pushed against the wall by the finger: the reported forces on the
    part (floor, wall, finger) plus its weight sum to zero, and the finger's is the applied push."""
    s, profile = scene
    r = profile.fingertip_radius
    finger = FloatingFinger(s, profile, np.array([GEOM.L + r, 0.0, 0.01]))
    push, bodies = 1.0, {"floor": s.floor, "wall": s.wall, "finger": finger.body}
    forces = {name: np.zeros(2) for name in bodies}
    for step in range(600):
        finger.apply(np.array([-push, 0.0, 0.0]))
        s.step()
        if step >= 400:  # the mean over 0.2 s at rest: single-step forces chatter (replay-notes)
            for name, c in s.contacts(bodies, 5e-4).items():
                forces[name] += np.array(c.force) / 200
    total = sum(forces.values()) + np.array([0.0, MASS * G])
    assert np.abs(total).max() < 0.01
    assert forces["finger"] == pytest.approx([-push, 0.0], abs=0.01)
    # how floor friction shares the push is indeterminate; the directions are not
    assert forces["wall"][0] > 0.5 * push and forces["floor"][1] > 0.5 * MASS * abs(G)
