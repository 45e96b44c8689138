"""Every command that needs a link picks the same default end link and says which on stderr (one line);
with --link it says nothing; --json stdout stays pure JSON and names the link."""

from __future__ import annotations

import json

import pytest

from tests.cli._helpers import run
from tests.conftest import CORPUS

UR5 = next(str(p) for p in CORPUS if str(p).endswith("ur_description/urdf/ur5_robot.urdf"))
PANDA = next(str(p) for p in CORPUS if str(p).endswith("panda_description/urdf/panda.urdf"))
LINE = "link: {} (default: {}; --link to choose)\n"


@pytest.mark.parametrize(("model", "link", "reason"), [
    (UR5, "tool0", "fixed to wrist_3_link, the end of the longest actuated chain"),
    (PANDA, "panda_hand_tcp", "fixed to panda_hand, the hand on the longest actuated chain"),
])
def test_dof_and_jacobian_agree_and_say_which(capsys, model, link, reason):
    code, out, err = run(capsys, "dof", model, "--json")
    assert code == 0 and err == LINE.format(link, reason)
    doc = json.loads(out)
    assert doc["end_effector"] == link and doc["task_rank"] == 6
    code, out, err = run(capsys, "jacobian", model, "--json")
    assert code == 0 and err == LINE.format(link, reason) and json.loads(out)["link"] == link
    code, out, err = run(capsys, "dof", model, "--link", link)
    assert code == 0 and err == "" and f"end effector {link!r}" in out


def test_workspace_says_which(capsys):
    code, out, err = run(capsys, "workspace", UR5, "--samples", "2000", "--resolution", "0.2", "--quiet", "--json")
    assert code == 0 and err.startswith(LINE.format("tool0", "fixed to wrist_3_link, the end of the longest "
                                                                "actuated chain"))
    assert json.loads(out)["link"] == "tool0"
    code, out, err = run(capsys, "workspace", "planar_3r", "--samples", "2000", "--quiet", "--link", "link2")
    assert code == 0 and "link:" not in err and "workspace of link2" in out


def test_ik_and_cspace_say_which(capsys, tmp_path):
    code, out, err = run(capsys, "ik", "planar_3r", "--xyz", "1.5 0.8 0", "--position-only", "--json")
    assert code == 0 and err == LINE.format("gripper", "fixed to link3, the end of the longest actuated chain")
    assert json.loads(out)["link"] == "gripper"
    pytest.importorskip("matplotlib")
    code, _, err = run(capsys, "cspace", "--planar", "RR", "--lengths", "1 0.5", "--points", "20", "-o",
                       str(tmp_path / "c.png"))
    assert code == 0 and err.startswith(LINE.format("flange", "fixed to link2, the end of the longest actuated chain"))


def test_a_bad_link_is_an_error_listing_the_links(capsys):
    code, out, err = run(capsys, "dof", UR5, "--link", "tool1")
    assert code != 0 and "tool0" in out + err and "Traceback" not in out + err
