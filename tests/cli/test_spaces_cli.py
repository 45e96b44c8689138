"""``kinetree workspace | plot | animate | cspace``: JSON, pictures, Dask options; bad input is one error line."""

from __future__ import annotations

import json
import math

import pytest

from kinetree.cli import cli
from kinetree.cli._spaces import SPACES_COMMANDS
from tests.cli._helpers import run

for _command in SPACES_COMMANDS:  # what the lead's `cli.add_command(...)` lines do; idempotent
    if _command.name not in cli.commands:
        cli.add_command(_command)


def test_workspace_json_of_the_2r(capsys):
    code, out, err = run(capsys, "workspace", "--planar", "RR", "--lengths", "1 0.5", "--samples", "262144",
                         "--resolution", "0.02", "--method", "sobol", "--json")
    assert code == 0, err
    doc = json.loads(out)
    assert {"link", "samples", "bounds", "reach", "area", "resolution"} <= set(doc)
    assert doc["link"] == "flange" and doc["samples"] == 262144 and doc["resolution"] == 0.02
    assert abs(doc["area"] - 2 * math.pi) / (2 * math.pi) < 0.04
    assert doc["reach"]["max"] == pytest.approx(1.5, abs=1e-3)
    assert "volume" not in doc


def test_workspace_text_and_plot(capsys, tmp_path):
    out_png = tmp_path / "ws.png"
    code, out, err = run(capsys, "workspace", "planar_3r", "--samples", "20000", "--plot", str(out_png))
    assert code == 0, err
    assert "planar_3r: workspace of gripper" in out and "area" in out and "reach" in out
    assert out_png.stat().st_size > 1000
    assert f"wrote {out_png}" in err


def test_workspace_spatial_volume_and_dexterous(capsys):
    code, out, _ = run(capsys, "workspace", "lecture_chain", "--samples", "20000", "--json", "--quiet")
    assert code == 0 and "volume" in json.loads(out)
    code, out, _ = run(capsys, "workspace", "planar_3r", "--samples", "20000", "--pointing", "x", "--within", "15",
                       "--json")
    doc = json.loads(out)
    assert code == 0 and 0 < doc["accepted"] < doc["samples"]
    assert doc["orientation"]["tool_axis"] == [1.0, 0.0, 0.0]


def test_workspace_on_a_local_dask_cluster_matches(capsys):
    args = ["workspace", "--planar", "RR", "--lengths", "1 0.5", "--samples", "100000", "--json", "--color", "planar"]
    _, local, _ = run(capsys, *args)
    code, dask, err = run(capsys, *args, "--workers", "2")
    assert code == 0, err
    assert json.loads(dask) == json.loads(local) and "median" in json.loads(dask)["metric"]


def test_workspace_color_planar_summarises_the_2r_manipulability(capsys, tmp_path):
    """0.5 |sin θ2| for θ2 uniform on a full turn: max 0.5, median 0.5 sin(π/4)."""
    png = tmp_path / "ws.png"
    args = ["workspace", "--planar", "RR", "--lengths", "1 0.5", "--samples", "100000", "--resolution", "0.05"]
    code, out, err = run(capsys, *args, "--color", "planar", "--json", "--plot", str(png))
    assert code == 0, err
    doc = json.loads(out)
    assert doc["metric"]["name"] == "planar" and doc["metric"]["samples"] == 100000
    assert doc["metric"]["max"] == pytest.approx(0.5, abs=1e-4) and 0 <= doc["metric"]["min"] < 1e-3
    assert doc["metric"]["median"] == pytest.approx(0.5 * math.sin(math.pi / 4), abs=3e-3)
    assert png.stat().st_size > 1000 and f"wrote {png}" in err
    code, plain, _ = run(capsys, *args, "--json")
    code, none, _ = run(capsys, *args, "--json", "--color", "none")
    assert "metric" not in json.loads(plain) and json.loads(none) == json.loads(plain)
    doc.pop("metric")
    assert doc == json.loads(plain)  # the measures themselves do not change


def test_workspace_color_text_and_the_zero_metric_note(capsys, tmp_path):
    png = tmp_path / "scara.png"
    code, out, err = run(capsys, "workspace", "scara", "--samples", "20000", "--color", "translational",
                         "--plot", str(png), "--quiet")
    assert code == 0, err
    line = [ln for ln in out.splitlines() if ln.startswith("translational")][0]
    assert "min" in line and "median" in line and "max" in line and "√det(Jᵥ Jᵥᵀ)" in line
    assert png.stat().st_size > 1000 and "note:" not in err
    code, out, err = run(capsys, "workspace", "planar_3r", "--samples", "5000", "--color", "manipulability")
    assert code == 0 and "max 0 " in out
    assert "note: manipulability is 0 at every sample" in err and "--color planar" in err


def test_workspace_color_choices_are_the_metrics():
    from kinetree.cli._spaces import _COLORS
    from kinetree.spaces import WorkspaceMetric

    assert ("none",) + tuple(m.value for m in WorkspaceMetric) == _COLORS


def test_workspace_bad_color_lists_the_valid_ones(capsys):
    code, _, err = run(capsys, "workspace", "planar_3r", "--color", "yoshikawa")
    assert code == 2 and "Traceback" not in err
    assert "'yoshikawa' is not one of 'none', 'manipulability', 'translational', 'rotational', 'planar', " \
           "'inverse_condition'" in err
    code, _, err = run(capsys, "workspace", "scara", "--color", "planar", "--samples", "10")
    assert code == 2 and err.strip().splitlines()[-1].startswith("kinetree: error: metric 'planar'")
    assert "choose one of 'manipulability', 'translational', 'rotational', 'inverse_condition'" in err


@pytest.mark.parametrize("argv, message", [
    (["workspace", "planar_3r", "--link", "nope"], "link 'nope' not found; links are"),
    (["workspace", "planar_3r", "--resolution", "0"], "resolution must be a positive number"),
    (["workspace", "planar_3r", "--scheduler", "tcp://127.0.0.1:1", "--workers", "2"], "not both"),
    (["workspace", "planar_3r", "--pointing", "up"], "--pointing 'up'"),
    (["workspace", "planar_3r", "--tool-axis", "x"], "give --pointing too"),
    (["workspace"], "give one robot"),
    (["cspace", "planar_3r", "-o", "x.png"], "nq = 2"),
    (["plot", "planar_3r", "--q", "1 2", "-o", "x.png"], "nq = 3"),
    (["plot", "planar_3r", "-o", "x.abc"], "valid suffixes are"),
    (["animate", "planar_3r", "--from", "0 0 0", "--to", "1 1 1", "-o", "x.avi"], "'.gif', '.mp4'"),
])
def test_bad_input_is_one_line(capsys, tmp_path, monkeypatch, argv, message):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(capsys, *argv)
    assert code == 2
    assert message in err and "Traceback" not in err
    assert err.strip().splitlines()[-1].startswith("kinetree: error:")


def test_plot_animate_cspace_write_files(capsys, tmp_path):
    robot_png, gif, cspace_png = tmp_path / "r.png", tmp_path / "r.gif", tmp_path / "c.png"
    assert run(capsys, "plot", "planar_3r", "--q", "theta1=0.3 theta2=-0.5", "-o", str(robot_png))[0] == 0
    assert run(capsys, "plot", "lecture_chain", "-o", str(tmp_path / "s.png"), "--no-frames")[0] == 0
    assert run(capsys, "animate", "planar_3r", "--from", "0 0 0", "--to", "1 -1 1", "--frames", "4",
               "-o", str(gif))[0] == 0
    assert run(capsys, "cspace", "--planar", "RR", "--lengths", "1 0.5", "--quantity", "x", "--points", "50",
               "-o", str(cspace_png))[0] == 0
    for path in (robot_png, gif, cspace_png):
        assert path.stat().st_size > 1000
