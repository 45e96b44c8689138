"""The scene description: primitives with their materials and origins, meshes found like the reader finds
them, placeholders (never failures) for missing files, decimation, and Talos quickly."""

from __future__ import annotations

import time

import numpy as np
import pytest

import kinetree
from kinetree.io import parse_urdf_string
from kinetree.io._robot_from_urdf import robot_from_urdf
from kinetree.model._robot import assemble
from kinetree.viz._meshes import MeshLoader
from kinetree.viz._scene import DEFAULT_RGBA, PLACEHOLDER_RGBA, base_dir_of, build_scene, link_poses
from kinetree.viz._shapes import box_mesh, sphere_mesh
from tests.conftest import CORPUS, corpus_id
from tests.viewer._robots import mesh_robot, two_placeholder_urdf, write_binary_stl


def test_urdf_exercise_primitives_materials_and_poses():
    robot = kinetree.load("urdf_exercise")
    scene = build_scene(robot)
    visuals = scene.of_kind("visual")
    assert [g.link for g in visuals] == ["base", "carriage", "column", "ball", "arm"]
    assert [g.label.split()[0] for g in visuals] == ["box", "box", "cylinder", "sphere", "cylinder"]
    assert visuals[2].rgba == (0.85, 0.2, 0.15, 1.0) and visuals[3].rgba == (0.2, 0.7, 0.3, 1.0)
    assert np.allclose(visuals[2].T_link_geometry[:3, 3], (0, 0, 0.5))
    assert len(scene.of_kind("collision")) == 5 and not scene.warnings

    q = [0.3, 0.8, 0.6]
    Ts = link_poses(robot, q)
    (g, world), = [(g, m) for g, m in scene.world_meshes(Ts) if g.link == "column"]
    T_root_column = robot.fk(q, "column")
    centre = world.vertices.mean(axis=0)
    assert np.allclose(centre, T_root_column[:3, :3] @ (0, 0, 0.5) + T_root_column[:3, 3], atol=1e-9)


def test_robot_without_source_draws_nothing():
    robot = kinetree.load("planar_3r")
    bare = assemble(robot.name, robot.link_names, robot.joints)
    assert build_scene(bare).geometries == ()
    assert base_dir_of(bare) is None


def test_relative_mesh_found_next_to_the_urdf_with_scale_and_colour(tmp_path):
    box = box_mesh((1, 1, 1))
    write_binary_stl(tmp_path / "part.stl", box.vertices, box.faces)
    urdf = tmp_path / "r.urdf"
    urdf.write_text(mesh_robot("part.stl", scale="2 1 1", color=True))
    robot = kinetree.load(urdf)
    assert base_dir_of(robot) == tmp_path.resolve()
    g, = build_scene(robot, kinds=("visual",)).geometries
    assert g.warning is None and g.label == "part.stl" and g.rgba == (0.0, 1.0, 0.0, 1.0)
    assert len(g.mesh.vertices) == 8  # STL corners merged
    assert np.allclose(g.mesh.vertices.max(axis=0), (1.0, 0.5, 0.5))


def test_package_uri_through_package_roots_and_the_empty_package_slip(tmp_path):
    pkg = tmp_path / "share" / "my_robot" / "meshes"
    pkg.mkdir(parents=True)
    box = box_mesh((1, 1, 1))
    write_binary_stl(pkg / "m.stl", box.vertices, box.faces)
    loader = MeshLoader(package_roots=[tmp_path / "share"])
    assert loader.load("package://my_robot/meshes/m.stl").warning is None
    assert loader.load("package:///my_robot/meshes/m.stl").warning is None
    assert loader.load("package://other/meshes/m.stl").warning is not None


def test_obj_and_ascii_stl_through_trimesh(tmp_path):
    import trimesh

    shape = trimesh.creation.icosphere(subdivisions=2)
    shape.export(tmp_path / "ball.obj")
    shape.export(tmp_path / "ball.stl", file_type="stl_ascii")
    loader = MeshLoader(base_dir=tmp_path)
    for name in ("ball.obj", "ball.stl"):
        loaded = loader.load(name)
        assert loaded.warning is None, loaded.warning
        assert len(loaded.mesh.faces) == len(shape.faces)


def test_missing_and_unreadable_meshes_become_labelled_placeholders(tmp_path):
    urdf = two_placeholder_urdf(tmp_path)
    scene = build_scene(kinetree.load(urdf), kinds=("visual",))
    missing, junk = scene.geometries
    assert missing.is_placeholder and missing.rgba == PLACEHOLDER_RGBA and missing.label == "missing: gone.stl"
    assert "not found" in missing.warning and "could not be read" in junk.warning
    assert junk.is_placeholder and junk.label == "unreadable: junk.stl"
    assert len(scene.warnings) == 2 and "link 'base' visual 0" in scene.warnings[0]


def test_a_missing_mesh_is_described_as_kinetree_check_describes_it(tmp_path, monkeypatch):
    from kinetree.io.urdf import check_urdf

    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    urdf = tmp_path / "r.urdf"
    urdf.write_text(mesh_robot("package://nonexistent_pkg/x.stl"))
    scene = build_scene(kinetree.load(urdf), kinds=("visual",), package_roots=[tmp_path / "ws"])
    (checked,) = check_urdf(urdf, package_roots=[tmp_path / "ws"])
    assert scene.geometries[0].warning == checked.message and "--package-root" in checked.message


def _collada(nodes: str, bind: str = "") -> str:
    """A COLLADA document: one triangle geometry ``tri``, instanced by ``nodes`` (``{bind}`` in them)."""
    return f"""<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="tri"><mesh>
    <source id="p"><float_array id="pa" count="9">0 0 0 1 0 0 0 1 0</float_array>
      <technique_common><accessor source="#pa" count="3" stride="3"><param name="X" type="float"/>
        <param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles material="m" count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s">{nodes.format(bind=bind)}</visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>"""


_TWO_NODES = ('<node id="a"><instance_geometry url="#tri">{bind}</instance_geometry></node>'
              '<node id="b"><matrix>0.5 0 0 2 0 0.5 0 0 0 0 0.5 0 0 0 0 1</matrix>'
              '<instance_geometry url="#tri">{bind}</instance_geometry></node>')
_BROKEN_MATERIAL = ('<bind_material><technique_common><instance_material symbol="m" target="#not-there"/>'
                    '</technique_common></bind_material>')


def test_dae_scene_is_one_mesh_in_the_scene_frame(tmp_path):
    """trimesh reads a .dae as a scene: its nodes' geometries are concatenated with their transforms."""
    pytest.importorskip("collada")
    (tmp_path / "two.dae").write_text(_collada(_TWO_NODES))
    loaded = MeshLoader(base_dir=tmp_path).load("two.dae")
    assert loaded.warning is None, loaded.warning
    assert len(loaded.mesh.faces) == 2
    assert np.allclose(loaded.mesh.vertices.min(axis=0), 0) and np.allclose(loaded.mesh.vertices.max(axis=0),
                                                                              (2.5, 1, 0))


def test_dae_with_a_broken_material_still_draws_its_triangles(tmp_path):
    """pycollada drops an instance whose material does not resolve; the triangles are read without it."""
    pytest.importorskip("collada")
    (tmp_path / "broken.dae").write_text(_collada(_TWO_NODES, _BROKEN_MATERIAL))
    loaded = MeshLoader(base_dir=tmp_path).load("broken.dae")
    assert loaded.warning is None, loaded.warning
    assert len(loaded.mesh.faces) == 2 and np.isclose(loaded.mesh.vertices[:, 0].max(), 2.5)
    assert loaded.rgba is None  # the URDF's or the default colour


def test_dae_without_pycollada_says_what_to_install(tmp_path, monkeypatch):
    import importlib.util

    (tmp_path / "two.dae").write_text(_collada(_TWO_NODES))
    find_spec = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "collada" else find_spec(name, *a))
    loaded = MeshLoader(base_dir=tmp_path).load("two.dae")
    assert "needs pycollada: pip install pycollada" in loaded.warning and "no triangles" not in loaded.warning


ANYMAL_B = [p for p in CORPUS if corpus_id(p) == "anymal_b_simple_description/robots/anymal.urdf"]


@pytest.mark.skipif(not ANYMAL_B, reason="example-robot-data has no anymal_b_simple_description")
def test_anymal_b_feet_load():
    """The foot's material names a texture surface that is not in the file; the foot is 0.36 m long after
    its node's millimetre-to-metre scale, and every mesh of the robot loads."""
    pytest.importorskip("collada")
    urdf = ANYMAL_B[0]
    foot = urdf.parents[1] / "meshes" / "foot" / "anymal_foot.dae"
    loaded = MeshLoader(base_dir=foot.parent).load(foot.name)
    assert loaded.warning is None, loaded.warning
    assert len(loaded.mesh.faces) == 81 + 4484 + 39
    extent = loaded.mesh.vertices.max(axis=0) - loaded.mesh.vertices.min(axis=0)
    assert np.allclose(extent, (0.0619, 0.0619, 0.3613), atol=1e-3)
    scene = build_scene(kinetree.load(urdf), kinds=("visual",), package_roots=[urdf.parents[4]], max_faces=2000)
    feet = [g for g in scene.geometries if g.label == "anymal_foot.dae"]
    assert len(feet) == 4 and not any(g.is_placeholder for g in scene.geometries), scene.warnings


def test_huge_mesh_is_decimated(tmp_path):
    dense = sphere_mesh(0.5, segments=300)
    write_binary_stl(tmp_path / "dense.stl", dense.vertices, dense.faces)
    loaded = MeshLoader(base_dir=tmp_path, max_faces=5000).load("dense.stl")
    assert len(dense.faces) > 80_000 and len(loaded.mesh.faces) <= 5000


def test_mesh_cache_reads_a_file_once(tmp_path, monkeypatch):
    box = box_mesh((1, 1, 1))
    write_binary_stl(tmp_path / "p.stl", box.vertices, box.faces)
    loader = MeshLoader(base_dir=tmp_path)
    first = loader.load("p.stl")
    monkeypatch.setattr("kinetree.viz._meshes._read", lambda *a: pytest.fail("read twice"))
    assert loader.load("p.stl").mesh is first.mesh


def test_default_colour_without_material():
    robot = robot_from_urdf(parse_urdf_string(
        '<robot name="r"><link name="l"><visual><geometry><sphere radius="1"/></geometry></visual></link></robot>'))
    assert build_scene(robot).geometries[0].rgba == DEFAULT_RGBA


TALOS = [p for p in CORPUS if corpus_id(p) == "talos_data/robots/talos_full_v2.urdf"]


@pytest.mark.skipif(not TALOS, reason="example-robot-data has no talos_full_v2.urdf")
def test_talos_scene_with_every_mesh_in_well_under_two_seconds():
    path = TALOS[0]
    share = path.parents[4]  # share/example-robot-data/robots/talos_data/robots/x.urdf: the folder of packages
    started = time.perf_counter()
    robot = kinetree.load(path)
    scene = build_scene(robot, package_roots=[share])
    elapsed = time.perf_counter() - started
    assert not scene.warnings, scene.warnings[:3]
    assert len(scene.of_kind("visual")) > 40
    assert elapsed < 2.0, f"Talos scene took {elapsed:.2f} s"

