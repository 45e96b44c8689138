"""`kinetree dof` on the lecture's mechanisms (TOML) and on every bundled robot."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from kinetree.robots import BUNDLED
from tests.cli._helpers import run

MECHANISMS = sorted((Path(__file__).parent.parent.parent / "examples" / "mechanisms").glob("*.toml"))
REQUIRED = {"space", "links", "joints", "grubler", "mobility", "dependent_constraints"}

#: (Grübler, mobility) of the lecture's worked examples, from LECTURE.md's table
LECTURE = {"lecture_1": (4, 4), "lecture_2": (4, 4), "lecture_3": (5, 5), "lecture_4": (1, 1), "lecture_5": (1, 1),
           "lecture_6": (1, 1), "lecture_7": (3, 3), "lecture_8": (0, 1), "lecture_9": (4, 4)}


def test_all_nine_lecture_examples_are_there():
    assert {p.name.split("_")[0] + "_" + p.name.split("_")[1] for p in MECHANISMS if p.name.startswith("lecture")} \
        == set(LECTURE)


@pytest.mark.parametrize("path", MECHANISMS, ids=lambda p: p.stem)
def test_dof_json_on_mechanisms(capsys, path):
    code, out, _ = run(capsys, "dof", str(path), "--json")
    assert code == 0
    doc = json.loads(out)
    assert set(doc) >= REQUIRED
    key = "_".join(path.stem.split("_")[:2])
    if key in LECTURE:
        assert (doc["grubler"], doc["mobility"]) == LECTURE[key]
        assert doc["dependent_constraints"] == doc["mobility"] - doc["grubler"]


def test_dof_text_on_example_8(capsys):
    code, out, _ = run(capsys, "dof", str(next(p for p in MECHANISMS if p.name.startswith("lecture_8"))))
    assert code == 0 and "3(5 − 1 − 6) + 6 = 0" in out and "dependent" in out


@pytest.mark.parametrize("name", list(BUNDLED))
def test_dof_on_every_bundled_robot(capsys, name):
    code, out, _ = run(capsys, "dof", name, "--json")
    assert code == 0
    doc = json.loads(out)
    assert set(doc) >= REQUIRED and doc["mobility"] == doc["grubler"] and doc["dependent_constraints"] == 0
    assert 1 <= doc["task_rank"] <= 6
    code, out, _ = run(capsys, "dof", name)
    assert code == 0 and "task space" in out


def test_dof_on_an_expression_and_a_bad_mechanism(capsys, tmp_path):
    code, out, _ = run(capsys, "dof", "--expr", "Rz(q1) Tx(1) Rz(q2) Tx(1)", "--json")
    assert code == 0 and json.loads(out)["task_rank"] == 2  # two joints: at most 2 of (vx, vy, ωz)
    bad = tmp_path / "bad.toml"
    bad.write_text('space = "planar"\nground = "g"\n[[joint]]\ntype = "S"\nbetween = ["g", "a"]\n')
    code, _, err = run(capsys, "dof", str(bad))
    assert code == 2 and "S" in err and "Traceback" not in err
