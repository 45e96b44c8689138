"""Small URDF texts for the viewer tests, and a binary STL writer."""

from __future__ import annotations

from pathlib import Path

import numpy as np

ALL_JOINTS = """<?xml version="1.0"?>
<robot name="all_joints">
  <material name="blue"><color rgba="0 0 1 1"/></material>
  <link name="base"><visual><geometry><box size="1 1 1"/></geometry><material name="blue"/></visual></link>
  <link name="a"/><link name="b"/><link name="c"/><link name="d"/><link name="e"/><link name="f"/>
  <joint name="rev" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="2" effort="1" velocity="1"/></joint>
  <joint name="cont" type="continuous"><parent link="a"/><child link="b"/></joint>
  <joint name="pris" type="prismatic"><parent link="b"/><child link="c"/>
    <limit lower="0.1" upper="0.3" effort="1" velocity="1"/></joint>
  <joint name="follow" type="revolute"><parent link="c"/><child link="d"/>
    <limit lower="-9" upper="9" effort="1" velocity="1"/><mimic joint="rev" multiplier="2" offset="0.1"/></joint>
  <joint name="plane" type="planar"><parent link="d"/><child link="e"/><axis xyz="0 0 1"/></joint>
  <joint name="free" type="floating"><parent link="e"/><child link="f"/></joint>
</robot>
"""


def mesh_robot(filename: str, scale: str = "1 1 1", color: bool = False) -> str:
    """One link drawn by a mesh (optionally with a URDF colour) and a box collision."""
    material = '<material name="m"><color rgba="0 1 0 1"/></material>' if color else ""
    return f"""<?xml version="1.0"?>
<robot name="meshy">
  <link name="base">
    <visual><origin xyz="0 0 1"/><geometry><mesh filename="{filename}" scale="{scale}"/></geometry>{material}</visual>
    <collision><geometry><box size="0.1 0.2 0.3"/></geometry></collision>
  </link>
</robot>
"""


def write_binary_stl(path: Path, vertices: np.ndarray, faces: np.ndarray) -> Path:
    """A binary STL file of the given triangles."""
    tri = np.asarray(vertices, dtype="<f4")[faces]
    record = np.zeros(len(tri), dtype=[("n", "<f4", (3,)), ("v", "<f4", (3, 3)), ("a", "<u2")])
    record["v"] = tri
    path.write_bytes(b"\0" * 80 + np.uint32(len(tri)).tobytes() + record.tobytes())
    return path


def two_placeholder_urdf(tmp_path) -> Path:
    """A URDF in ``tmp_path`` whose link 'base' names a missing mesh and whose link 'other' an unreadable one."""
    (tmp_path / "junk.stl").write_bytes(b"not a mesh at all")
    urdf = tmp_path / "r.urdf"
    urdf.write_text(mesh_robot("nowhere/gone.stl").replace("</robot>", "") +
                    mesh_robot("junk.stl").split("<robot name=\"meshy\">")[1].replace('"base"', '"other"')
                    .replace("</robot>", '<joint name="j" type="fixed"><parent link="base"/>'
                             '<child link="other"/></joint></robot>'))
    return urdf
