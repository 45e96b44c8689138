"""The public surface of ``kinetree.io.urdf`` and the lazy ``kinetree.io`` re-export."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import kinetree.io
import kinetree.io.urdf as urdf

SRC = Path(urdf.__file__).parent

EXPECTED = {
    "JOINT_TYPES", "Box", "Calibration", "Capsule", "Collision", "Cylinder", "Dynamics", "Extra", "Geometry",
    "Inertia", "Inertial", "UrdfJointType", "UrdfLimit", "Material", "Mesh", "UrdfMimic", "Origin", "SafetyController",
    "Sphere", "UrdfJoint", "UrdfLink", "UrdfRobot", "Visual", "check_urdf", "check_urdf_string",
    "parse_urdf_string", "read_urdf", "resolve_mesh_path", "write_urdf", "urdf_to_string",
}


def test_all_is_the_documented_surface():
    assert set(urdf.__all__) == EXPECTED
    for name in urdf.__all__:
        value = getattr(urdf, name)
        if callable(value) and not name.isupper() and name not in ("Geometry", "UrdfJointType"):
            assert value.__doc__ and value.__doc__.strip(), name


def test_joint_types_are_the_spec_types():
    assert urdf.JOINT_TYPES == ("fixed", "revolute", "continuous", "prismatic", "planar", "floating")


def test_read_urdf_documents_lenient_repairs():
    doc = urdf.read_urdf.__doc__
    assert "strict=False" in doc and "UrdfLimit(0, 0, 0, 0)" in doc and "mimic" in doc


def test_io_reexports_the_readers():
    assert kinetree.io.read_urdf is urdf.read_urdf
    assert kinetree.io.check_urdf is urdf.check_urdf


def test_importing_kinetree_io_is_lazy():
    code = "import sys, kinetree.io; print('lxml' in sys.modules, 'numpy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env={"PYTHONPATH": str(SRC.parents[2])}).stdout
    assert out.split() == ["False", "False"]


def test_modules_stay_small():
    for module in SRC.glob("*.py"):
        assert len(module.read_text().splitlines()) < 400, module.name


def test_a_lone_surrogate_is_a_diagnostic_not_an_exception():
    """A str holding a lone surrogate (e.g. decoded with errors='surrogateescape') cannot be encoded: its
    line in the diagnostics, never a UnicodeEncodeError (issue "Reliability", item 2)."""
    from kinetree import URDFError
    from kinetree.io.urdf import check_urdf_string, parse_urdf_string

    text = '<robot name="a">\n<link name="b\udcff"/></robot>'
    (d,) = check_urdf_string(text)
    assert d.severity == "error" and d.line == 2 and "U+DCFF" in d.message
    with pytest.raises(URDFError, match="lone surrogate"):
        parse_urdf_string(text)
