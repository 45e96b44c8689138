"""Pinocchio with coal as the collision oracle: buildGeomFromUrdf (COLLISION), addAllCollisionPairs,
removeCollisionPairs with the SRDF; obstacles as geometry objects on the universe joint, paired with
every robot geometry."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from tests.conftest import CORPUS
from tests.fk.test_pinocchio_corpus import _load_kinetree, _pin_q

pin = pytest.importorskip("pinocchio")
coal = pytest.importorskip("coal")

#: example-robot-data's robots folder and the folder package:// URIs resolve from
ROBOTS = next((d for p in CORPUS[:1] for d in p.parents if d.name == "robots" and d.parent.name == "example-robot-data"),
              None)
SHARE = ROBOTS.parent.parent if ROBOTS is not None else None

#: SRDFs whose URDF has another name (as example-robot-data's loaders pair them)
SRDF_URDF = {
    "talos_data/srdf/talos.srdf": "talos_data/robots/talos_reduced.urdf",
    "ur_description/srdf/ur5.srdf": "ur_description/urdf/ur5_robot.urdf",
    "hyq_description/srdf/hyq.srdf": "hyq_description/robots/hyq_no_sensors.urdf",
    "baxter_description/srdf/baxter_manipulation.srdf": "baxter_description/urdf/baxter.urdf",
    "solo_description/srdf/solo.srdf": "solo_description/robots/solo12.urdf",
    "alexander_description/srdf/alexander.srdf": "alexander_description/urdf/alexander_v1.lowerBodyOnly.urdf",
}


def srdf_pairs() -> list[tuple[str, Path, Path]]:
    """``(id, srdf, urdf)`` of every SRDF of the corpus with its URDF (those without one left out)."""
    if ROBOTS is None:
        return []
    out = []
    for srdf in sorted(ROBOTS.rglob("*.srdf")):
        rel = srdf.relative_to(ROBOTS).as_posix()
        if rel in SRDF_URDF:
            urdf = ROBOTS / SRDF_URDF[rel]
        else:
            same = sorted(u for u in srdf.parent.parent.rglob("*.urdf") if u.stem == srdf.stem)
            urdf = same[0] if same else None
        if urdf is not None and urdf.is_file():
            out.append((rel, srdf, urdf))
    return out


class Oracle:
    """Pinocchio's model, geometry model and data for one URDF (+ SRDF, + obstacles)."""

    def __init__(self, robot, urdf: Path, srdf: Path | None = None, obstacles=()) -> None:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self.model = pin.buildModelFromUrdf(str(urdf))
            self.geom = pin.buildGeomFromUrdf(self.model, str(urdf), pin.COLLISION, package_dirs=[str(SHARE)])
        n_robot = len(self.geom.geometryObjects)
        self.geom.addAllCollisionPairs()
        if srdf is not None:
            pin.removeCollisionPairs(self.model, self.geom, str(srdf))
        for name, shape, T in obstacles:
            k = self.geom.addGeometryObject(pin.GeometryObject(name, 0, pin.SE3(T[:3, :3], T[:3, 3]), shape))
            for i in range(n_robot):
                self.geom.addCollisionPair(pin.CollisionPair(i, k))
        self.robot = robot
        self.data, self.gdata = self.model.createData(), pin.GeometryData(self.geom)
        for request in self.gdata.collisionRequests:  # Pinocchio's default (no contact) takes coal's boolean
            request.enable_contact = True             # GJK, which misses some mesh penetrations of mm (the
                                                      # benchmark's notes); with contacts, coal's full answer

    def in_collision(self, q: np.ndarray) -> bool:
        return bool(pin.computeCollisions(self.model, self.data, self.geom, self.gdata,
                                          _pin_q(self.model, self.robot, q), False))


__all__ = ["SHARE", "Oracle", "_load_kinetree", "srdf_pairs"]
