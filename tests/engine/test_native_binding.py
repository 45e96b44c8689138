"""The native core's own guards, called directly (as nothing in kinetree does with bad arrays): for a batch a
wrong dtype, layout or writeability is a TypeError (never a silent copy to write into) and a wrong shape or
overlapping arrays return BAD_SHAPE with nothing written; for one configuration any numpy array that is not
exactly what the kernel reads returns BAD_SHAPE (the engine's general path then follows numpy's rules); a
plan with an index out of range is refused, chunks outside the batch are none; its constants are the Python
enums'."""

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
    assert p.native.fk_one(q, good, 2) == c.ErrorBit.OK
    read_only = np.full((4, 4), 7.0)
    read_only.setflags(write=False)
    misaligned = np.frombuffer(bytearray(16 * 8 + 1), np.float64, 16, offset=1).reshape(4, 4)
    misaligned.setflags(write=True)
    # numpy arrays that are not exactly a float64 configuration and a writeable, aligned, C-contiguous output
    # of the engine's shape: refused by code, nothing written (the engine then takes its general path, which
    # follows numpy's rules or names the problem)
    for bad_out in (np.full((4, 8), 7.0)[:, ::2], np.asfortranarray(np.full((4, 5), 7.0)[:, :4]), read_only,
                    np.full((4, 4), 7.0, np.float32), np.full((1, 4, 4), 7.0), np.full((3, 4), 7.0),
                    np.full((4, 4), 7.0).view(np.ma.MaskedArray)):
        assert p.native.fk_one(q, bad_out, 2) == c.ErrorBit.BAD_SHAPE and (np.asarray(bad_out) == 7.0).all()
    assert p.native.fk_one(q, misaligned, 2) == c.ErrorBit.BAD_SHAPE
    assert p.native.fk_one(q, np.zeros((1, 4, 4)), 3) == c.ErrorBit.OK  # (a list of one link: its shape)
    for bad_q in (np.zeros((2, robot.nq)), q.astype(np.float32), q[:-1], np.ma.masked_array(q, mask=True),
                  q.tolist()):
        assert p.native.fk_one(bad_q, good, 2) == c.ErrorBit.BAD_SHAPE
    with pytest.raises(TypeError):  # neither is a numpy array nor another array type of float64
        p.native.fk_one(q.tolist(), good.tolist(), 2)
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
    huge = 2**58  # chunk numbers whose rows would overflow: no chunk
    assert p.native.fk_range(q, out, huge - 1, huge) == c.ErrorBit.OK
    # threads that share a batch get q apart from out (each one copying it would copy it at another moment
    # of the writes): refused, nothing written
    inside = np.full(100 * 16, 7.0)
    state = np.zeros(c.StateSlot.SIZE, np.int64)
    state[c.StateSlot.N_CHUNKS] = 2
    assert p.native.fk_claim(inside[:100 * robot.nq].reshape(100, robot.nq), inside.reshape(100, 1, 4, 4),
                             state) == c.ErrorBit.BAD_SHAPE and (inside == 7.0).all()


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
    no_out = p.steps.copy()
    no_out["out_index"] = -1
    native.Plan(no_out.view(np.uint8), p.n_slots, -1, 0, p.nq, p.nv)  # (no pose out: a valid plan)
    with pytest.raises(ValueError):  # the root's pose into an output of no pose
        native.Plan(no_out.view(np.uint8), p.n_slots, 0, 0, p.nq, p.nv)


def test_arrays_refused_on_threads_end_the_call(plan):
    """Every thread refuses the same arrays before it claims a chunk: the call returns the code at once,
    nobody waits for chunks no thread will take."""
    from kinetree.engine._threads import run_claimed

    robot, p = plan
    inside = np.zeros(1000 * 16)
    q, out = inside[:1000 * robot.nq].reshape(1000, robot.nq), inside.reshape(1000, 1, 4, 4)
    for threads in (1, 2, 4):
        got = run_claimed(lambda state: p.native.fk_claim(q, out, state), 1000 // c.FK_CHUNK + 1, threads)
        assert got == c.ErrorBit.BAD_SHAPE and not inside.any()
