"""benchmarks/run.py imports and runs a tiny configuration (the benchmarks themselves are not tests)."""

from __future__ import annotations

import pytest

pytest.importorskip("pinocchio")
pytest.importorskip("numba")


def test_benchmark_quick_report(tmp_path, monkeypatch):
    from benchmarks import _peers, run

    monkeypatch.setattr(_peers, "others", lambda *a: {})  # peers are slow to import; the suite runs them
    monkeypatch.setattr(run, "interleave", lambda fns, repeats, inner: run.__dict__["_interleave_once"](fns))
    rows, notes = [], []
    run.bench_robot("UR5", *run.ROBOTS["UR5"], True, rows, notes)
    text = run.report(rows, notes, [], True)
    assert "| UR5 | single config, all links |" in text and "×" in text


def test_benchmark_ik_table(monkeypatch):
    import kinetree
    from benchmarks import _ik, run

    for peer in ("_pinocchio", "_rtb_cpp", "_rtb_py", "_ikpy", "_pk"):  # the suite runs kinetree's rows only
        monkeypatch.setattr(_ik, peer, lambda *a: None)
    rows, notes = [], []
    path = run.corpus_path(run.ROBOTS["UR5"][0])
    _ik.ik_rows("UR5", path, kinetree.load(path), run.ROBOTS["UR5"][1], 8, True, rows, notes)
    table = "\n".join(_ik.ik_table(rows))
    assert "| UR5 | kinetree Solver.solve, batched (8 seeds) | 8 |" in table and "%" in table
