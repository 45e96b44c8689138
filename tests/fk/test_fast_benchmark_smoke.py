"""benchmarks/run.py imports and runs a tiny configuration (the benchmarks themselves are not tests)."""

from __future__ import annotations

import pytest

pytest.importorskip("pinocchio")


def _noisy_peers(*args):
    """A peer that does what pytorch_kinematics, ikpy and friends do while they load a URDF."""
    import sys
    import warnings

    sys.stderr.write('Unknown attribute "D" in /robot[@name=\'ur5\']/joint/dynamics\n')
    warnings.warn_explicit("Link Base link is of type 'fixed' but set as active", UserWarning,
                           "/venv/lib/python3.11/site-packages/ikpy/chain.py", 76)
    return {"a_peer": "not installed here"}


def test_benchmark_quick_report(tmp_path, monkeypatch, capfd):
    """``run.py --quick`` prints its table and leaves the committed results.md alone; the peers' warnings
    and stderr lines are counted in the notes, not shown."""
    from benchmarks import _peers, run

    results = run.ROOT / "benchmarks" / "results.md"
    before = results.read_bytes()
    monkeypatch.setattr(_peers, "others", _noisy_peers)  # the real peers are slow to import; run.py runs them
    monkeypatch.setattr(run, "interleave", lambda fns, repeats, inner: run.__dict__["_interleave_once"](fns))
    assert run.main(["--quick", "--robots", "UR5", "--no-cold", "--no-ik", "--no-planning"]) == 0
    out, err = capfd.readouterr()
    assert results.read_bytes() == before
    assert "| UR5 | single config, all links |" in out and "×" in out
    assert "UR5: a_peer not measured: not installed here" in out
    assert "peers' warnings, not shown: UserWarning from ikpy ×1" in out
    assert "peers wrote 1 line to stderr, not shown; the first: `Unknown attribute" in out
    assert err == ""


def test_benchmark_out_writes_the_report(tmp_path, monkeypatch, capsys):
    from benchmarks import run

    def one_row(name, cid, link, quick, rows, notes, loaded=False):
        rows.append((name, "a measure", 1e-6, 2e-6, "a peer"))

    monkeypatch.setattr(run, "bench_robot", one_row)
    out = tmp_path / "quick.md"
    assert run.main(["--quick", "--robots", "UR5", "--no-cold", "--no-ik", "--no-planning", "--out", str(out)]) == 0
    text = out.read_text()
    assert "| UR5 | a measure | 1 µs | a peer | 2 µs | 2.00× |" in text
    assert capsys.readouterr().out == text + "\n"


def test_quiet_hides_only_the_peers_warnings(recwarn):
    """Warnings raised in installed packages or the peer adapters are counted; any other (kinetree's, which
    runs from src/) is shown; a log record without a handler goes to stderr, so it is counted too."""
    import logging
    import warnings

    from benchmarks import _peers

    notes = []
    with _peers.quiet(notes):
        warnings.warn_explicit("deprecated", DeprecationWarning, "/usr/lib/python3/dist-packages/kinpy/chain.py", 3)
        warnings.warn_explicit("deprecated", DeprecationWarning, "/usr/lib/python3/dist-packages/kinpy/chain.py", 3)
        warnings.warn_explicit("via the adapter", UserWarning, _peers.__file__, 1)
        warnings.warn("robot.fk runs the numpy reference", RuntimeWarning, stacklevel=1)
        logging.lastResort.handle(logging.makeLogRecord({"msg": "a peer's log record", "levelno": logging.WARNING}))
    assert [str(w.message) for w in recwarn] == ["robot.fk runs the numpy reference"]
    assert notes.pop() == "peers wrote 1 line to stderr, not shown; the first: `a peer's log record`"
    assert notes == ["peers' warnings, not shown: DeprecationWarning from kinpy ×2, "
                     "UserWarning from a peer, via _peers.py ×1"]


def test_benchmark_ik_table(monkeypatch):
    import kinetree
    from benchmarks import _ik, run

    for peer in ("_pinocchio", "_rtb_cpp", "_rtb_py", "_ikpy", "_pk"):  # the suite runs kinetree's rows only
        monkeypatch.setattr(_ik, peer, lambda *a: None)
    rows, notes = [], []
    path = run.corpus_path(run.ROBOTS["UR5"][0])
    _ik.ik_rows("UR5", path, kinetree.load(path), run.ROBOTS["UR5"][1], 8, True, rows, notes)
    table = "\n".join(_ik.ik_table(rows))
    from kinetree.ik._solve import DEFAULT_SEEDS

    assert f"| UR5 | kinetree Solver.solve, batched ({DEFAULT_SEEDS} seeds) | 8 |" in table and "%" in table
