"""The native core's own guards, called directly (as nothing in kinetree does with bad arrays): a wrong
dtype, layout or writeability is a TypeError (never a silent copy to write into), a wrong shape returns
BAD_SHAPE with nothing written, a plan with an index out of range is refused, chunks outside the batch
are none; its constants are the Python enums'."""

from __future__ import annotations

import numpy as np
import pytest

import kinetree
from kinetree.engine import _constants as c
from kinetree.engine._native import _check

native = pytest.importorskip("kinetree._native")


@pytest.fixture(scope="module")
def plan():
    robot = kinetree.load("lecture_chain")
    return robot, kinetree.compile(robot, robot.link_names[-1]).plan


def test_the_constants_are_the_python_enums():
    _check(native)  # raises ImportError naming any difference
    assert native.BAD_SHAPE == c.ErrorBit.BAD_SHAPE and native.STATE_SIZE == c.StateSlot.SIZE
    assert native.LOCAL == c.FrameCode.LOCAL and native.FLOATING == c.Motion.FLOATING


def test_one_configuration_refuses_bad_arrays(plan):
    robot, p = plan
    q = np.zeros(robot.nq)
    good = np.full((4, 4), 7.0)
    assert p.native.fk_one(q, good) == c.ErrorBit.OK
    with pytest.raises(TypeError):
        p.native.fk_one(q, np.zeros((4, 4), np.float32))
    read_only = np.zeros((4, 4))
    read_only.setflags(write=False)
    # numpy float64 arrays that are not a writeable C-contiguous output (or a batch for q): refused by code,
    # nothing written (the engine then takes its general path, which names the problem)
    for bad_out in (np.full((4, 8), 7.0)[:, ::2], np.asfortranarray(np.full((4, 5), 7.0)[:, :4]), read_only):
        assert p.native.fk_one(q, bad_out) == c.ErrorBit.BAD_SHAPE and (bad_out != 1.0).all()
    assert p.native.fk_one(np.zeros((2, robot.nq)), good) == c.ErrorBit.BAD_SHAPE
    with pytest.raises(TypeError):
        p.native.fk_one(q.astype(np.float32), good)
    with pytest.raises(TypeError):
        p.native.fk_one(q.tolist(), good)
    untouched = np.full((3, 4), 7.0)
    assert p.native.fk_one(q, untouched) == c.ErrorBit.BAD_SHAPE and (untouched == 7.0).all()
    assert p.native.fk_one(q[:-1], good) == c.ErrorBit.BAD_SHAPE
    J = np.full((6, robot.dof + 1), 7.0)
    assert p.native.jacobian_one(q, J, int(c.FrameCode.WORLD), None) == c.ErrorBit.BAD_SHAPE and (J == 7.0).all()
    J = np.zeros((6, robot.dof))
    assert p.native.jacobian_one(q, J, 9, None) == c.ErrorBit.BAD_SHAPE  # no such frame
    assert p.native.jacobian_one(q, J, int(c.FrameCode.LOCAL), np.zeros(4)) == c.ErrorBit.BAD_SHAPE


def test_batches_refuse_bad_arrays_and_stay_in_bounds(plan):
    robot, p = plan
    q = robot.random_configuration(np.random.default_rng(0), (100,))
    out = np.full((100, 1, 4, 4), 7.0)
    assert p.native.fk_range(q, out[:99], 0, 2) == c.ErrorBit.BAD_SHAPE and (out == 7.0).all()
    assert p.native.fk_range(q[:, :-1].copy(), out, 0, 2) == c.ErrorBit.BAD_SHAPE
    with pytest.raises(TypeError):
        p.native.fk_range(q[:, ::-1], out, 0, 2)  # a view: the caller makes it contiguous
    with pytest.raises(TypeError):
        p.native.fk_range(q, out[:, :, :, ::-1], 0, 2)
    assert p.native.fk_range(q, out, -5, -1) == c.ErrorBit.OK and (out == 7.0).all()  # no chunk
    assert p.native.fk_range(q, out, 1, 10**9) == c.ErrorBit.OK  # chunks 1 … the last, then none
    assert (out[: c.FK_CHUNK] == 7.0).all() and not (out[c.FK_CHUNK:] == 7.0).any()
    state = np.zeros(c.StateSlot.SIZE - 1, np.int64)
    assert p.native.fk_claim(q, out, state) == c.ErrorBit.BAD_SHAPE
    with pytest.raises(TypeError):
        p.native.fk_claim(q, out, np.zeros(c.StateSlot.SIZE, np.int32))


def test_a_plan_with_an_index_out_of_range_is_refused(plan):
    _, p = plan
    moving = int(np.flatnonzero(p.steps["motion"] != c.Motion.FIXED)[-1])
    for field, value in (("parent", 10**6), ("child", -2), ("q_start", 10**6), ("v_start", 10**6), ("motion", 99),
                         ("out_index", 5), ("axis_index", 3)):
        steps = p.steps.copy()
        steps[moving][field] = value
        if field == "axis_index":
            steps[moving]["motion"] = c.Motion.REV_ALIGNED
        with pytest.raises(ValueError):
            native.Plan(steps.view(np.uint8), p.n_slots, p.root_pos, p.n_out, p.nq, p.nv)
    with pytest.raises(ValueError):
        native.Plan(p.steps.view(np.uint8)[:-1], p.n_slots, p.root_pos, p.n_out, p.nq, p.nv)
