"""Robots and configurations the engine, IK and symbolic tests share: every joint type on one tree,
general axes with mimic joints, and random configurations with large angles."""

from __future__ import annotations

import numpy as np

from kinetree.joints import Joint, JointType, Mimic
from kinetree.model import Robot
from kinetree.model._robot import assemble

TOL = 1e-12
SKIP = {"ur_description/urdf/ur3.urdf"}  # not a robot (see test_pinocchio_corpus)


def random_q(robot: Robot, seed: int, n: int) -> np.ndarray:
    """``n`` random configurations of ``robot``, the first half with revolute angles in ±50 rad."""
    rng = np.random.default_rng(seed)
    q = robot.random_configuration(rng, (n,))
    for joint, c in zip(robot.joints, robot.coordinates):  # large angles: argument reduction
        if joint.nq and joint.type in (JointType.CONTINUOUS, JointType.REVOLUTE):
            q[: n // 2, c.start] = rng.uniform(-50.0, 50.0, size=n // 2)
    return q


def T(xyz, rpy) -> np.ndarray:
    """The 4×4 pose of a URDF origin: rotation ``rpy`` then translation ``xyz``."""
    from kinetree.spatial import rpy_to_matrix

    M = np.eye(4)
    M[:3, :3], M[:3, 3] = rpy_to_matrix(rpy), xyz
    return M


def robot_all_types() -> Robot:
    """Floating, planar (general and negative normals), general-axis revolute and prismatic, fixed and
    mimic joints on one tree (links world, base, cart, cart2, l1 … l7)."""
    joints = [
        Joint("float", JointType.FLOATING, "world", "base", T((0.1, 0, 0.2), (0.3, 0.2, 0.1))),
        Joint("plane", JointType.PLANAR, "base", "cart", T((0, 0.1, 0), (0, 0, 0)), axis=(0.2, 0.3, 1.0)),
        Joint("plane_z", JointType.PLANAR, "cart", "cart2", axis=(0, 0, -1)),
        Joint("r_gen", JointType.REVOLUTE, "cart2", "l1", T((0.1, 0.2, 0.3), (1.0, -0.5, 2.0)),
              axis=(1.0, 2.0, -0.5)),
        Joint("p_gen", JointType.PRISMATIC, "l1", "l2", T((0, 0, 0.3), (0, np.pi / 2, 0)), axis=(0.0, 1.0, 1.0)),
        Joint("r_neg", JointType.CONTINUOUS, "l2", "l3", T((0.2, 0, 0), (np.pi / 2, 0, -np.pi / 2)),
              axis=(0, -1, 0)),
        Joint("p_x", JointType.PRISMATIC, "l3", "l4", axis=(-1, 0, 0)),
        Joint("fix", JointType.FIXED, "l4", "l5", T((0.1, 0.1, 0.1), (0.1, 0.2, 0.3))),
        Joint("mim", JointType.REVOLUTE, "l5", "l6", T((0, 0, 0.1), (0, 0, np.pi)), axis=(1, 0, 0),
              mimic=Mimic("r_neg", -1.5, 0.25)),
        Joint("mim2", JointType.PRISMATIC, "l3", "l7", axis=(0, 0, 1), mimic=Mimic("p_x", 2.0, -0.1)),
    ]
    links = ["world", "base", "cart", "cart2", "l1", "l2", "l3", "l4", "l5", "l6", "l7"]
    return assemble("all_types", links, joints)


def robot_general_axes_and_mimic() -> Robot:
    """General and aligned axes, a fixed joint and three mimic joints on a tree (links base, l1 … l8)."""
    joints = [
        Joint("r_gen", JointType.REVOLUTE, "base", "l1", T((0.1, 0.2, 0.3), (1.0, -0.5, 2.0)), axis=(1.0, 2.0, -0.5)),
        Joint("p_gen", JointType.PRISMATIC, "l1", "l2", T((0, 0, 0.3), (0, np.pi / 2, 0)), axis=(0.0, 1.0, 1.0)),
        Joint("r_neg", JointType.CONTINUOUS, "l2", "l3", T((0.2, 0, 0), (np.pi / 2, 0, -np.pi / 2)), axis=(0, -1, 0)),
        Joint("p_x", JointType.PRISMATIC, "l3", "l4", axis=(-1, 0, 0)),
        Joint("fix", JointType.FIXED, "l4", "l5", T((0.1, 0.1, 0.1), (0.1, 0.2, 0.3))),
        Joint("mim", JointType.REVOLUTE, "l5", "l6", T((0, 0, 0.1), (0, 0, np.pi)), axis=(1, 0, 0),
              mimic=Mimic("r_neg", -1.5, 0.25)),
        Joint("mim2", JointType.PRISMATIC, "l3", "l7", axis=(0, 0, 1), mimic=Mimic("p_x", 2.0, -0.1)),
        Joint("mim3", JointType.REVOLUTE, "l7", "l8", axis=(0.3, -0.2, 0.9), mimic=Mimic("r_gen", 0.5, -1.0)),
    ]
    links = ["base", "l1", "l2", "l3", "l4", "l5", "l6", "l7", "l8"]
    return assemble("general_mimic", links, joints)
