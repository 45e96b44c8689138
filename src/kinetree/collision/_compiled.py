"""The compiled collision checks (``kinetree._collide``, coal's C++ narrow phase): a checker's native model,
and the batches run on the engine's threads."""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["SMALL_BATCH_CHUNKS", "native_model", "run_hits", "run_native"]

#: batches of fewer chunks (of kinetree._collide.CHUNK configurations) run on the calling thread alone
SMALL_BATCH_CHUNKS = 8


def native_model(checker: Any) -> Any:
    """The native model of a :class:`~kinetree.collision.Checker` (None where ``kinetree._collide`` was not built)."""
    try:
        from kinetree import _collide
    except ImportError:
        return None
    model = _collide.Model()
    kinds = {"box": 0, "sphere": 1, "cylinder": 2, "capsule": 3}
    links = checker._link_index + [-1] * len(checker.obstacles)  # obstacles: fixed in the root frame
    for s, link in zip(checker.shapes + checker.obstacles, links):
        T, center = np.ascontiguousarray(s.T_parent_shape, dtype=float), s._local_center()[None].copy()
        if s.kind in kinds:
            size = tuple(s.size) + (0.0,) * (3 - len(s.size))
            model.add_primitive(kinds[s.kind], *size, link, T, center, s.radius)
        else:
            model.add_mesh(np.ascontiguousarray(s.vertices, dtype=float), np.ascontiguousarray(s.faces, dtype=np.int64),
                           link, T, center, s.radius)
    moving = np.ones(len(checker.pairs), dtype=bool)
    moving[checker._fixed] = False  # decided once (_static_answers): never in the batch loop
    model.set_pairs(np.ascontiguousarray(checker.pairs[moving]), checker.padding)
    if checker._covers is not None:
        for k, cover in enumerate(checker._covers):
            if cover is not None:
                model.set_cover(k, np.ascontiguousarray(cover, dtype=float))
        model.spheres = True
    return model


def run_native(model: Any, Ts: np.ndarray, threads: int | None = None) -> np.ndarray:
    """``(B,)`` bools: the native model's answers for link poses ``Ts (B, n_links, 4, 4)``, on up to
    ``threads`` of the idle cores (None: every core)."""
    from kinetree import _collide
    from kinetree.engine._threads import available_cores, idle_cores, run_claimed

    out = np.zeros(len(Ts), dtype=np.uint8)
    n_chunks = (len(Ts) + _collide.CHUNK - 1) // _collide.CHUNK
    # a small batch (a planner's edge) on this thread: handing it to others costs more than it saves
    threads = idle_cores(threads or available_cores()) if n_chunks >= SMALL_BATCH_CHUNKS else 1
    err = (model.check_range(Ts, out, 0, n_chunks) if threads <= 1
           else run_claimed(lambda state: model.check_claim(Ts, out, state), n_chunks, threads))
    if err:  # the checker passed poses its model does not fit: a bug, never silent
        raise AssertionError(f"kinetree: the native collision model refused link poses of shape {Ts.shape}")
    return out.view(bool)


def run_hits(model: Any, Ts: np.ndarray, n_pairs: int) -> np.ndarray:
    """``(B, n_pairs)`` bools: every pair's answer for link poses ``Ts (B, n_links, 4, 4)``, on the engine's
    threads."""
    from kinetree import _collide
    from kinetree.engine._threads import available_cores, idle_cores, run_claimed

    hit = np.zeros((len(Ts), n_pairs), dtype=np.uint8)
    n_chunks = (len(Ts) + _collide.CHUNK - 1) // _collide.CHUNK
    err = run_claimed(lambda state: model.hits_claim(Ts, hit, state), n_chunks, idle_cores(available_cores()))
    if err:
        raise AssertionError(f"kinetree: the native collision model refused link poses of shape {Ts.shape}")
    return hit.view(bool)
