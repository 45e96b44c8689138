"""Dask scale-out: a LocalCluster of 2 workers gives bit-identical results to the in-process run."""

from __future__ import annotations

import numpy as np
import pytest

import kinetree
from kinetree.model import Robot
from kinetree.spaces import DaskError, dask_client, workspace

distributed = pytest.importorskip("distributed")


def _same(a, b) -> None:
    assert a.as_dict() == b.as_dict()
    assert np.array_equal(a.cells, b.cells) and np.array_equal(a.counts, b.counts)


@pytest.fixture(scope="module")
def threads_client():
    with dask_client(workers=2, processes=False, timeout=30) as client:
        yield client


def test_process_cluster_with_two_workers_matches_in_process():
    """The real thing once: LocalCluster(n_workers=2) with worker processes."""
    robot = kinetree.load("lecture_chain")
    expected = workspace(robot, samples=300_000, resolution=0.2, seed=5)
    with dask_client(workers=2, timeout=60) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        got = workspace(robot, samples=300_000, resolution=0.2, seed=5, client=client)
    _same(got, expected)


@pytest.mark.parametrize("chunk_size", [None, 10_000, 65_536 * 3])
@pytest.mark.parametrize("method", ["uniform", "sobol"])
def test_any_chunking_on_dask_matches_in_process(threads_client, chunk_size, method):
    robot = Robot.from_planar("RR", [1.0, 0.5])
    expected = workspace(robot, samples=200_000, resolution=0.02, method=method, seed=1)
    got = workspace(robot, samples=200_000, resolution=0.02, method=method, seed=1, client=threads_client,
                    chunk_size=chunk_size)
    _same(got, expected)


def test_unreachable_scheduler_is_one_error():
    with pytest.raises(DaskError, match="cannot connect"), dask_client("tcp://127.0.0.1:1", timeout=2):
        pass


def test_zero_workers_is_an_error():
    with pytest.raises(DaskError, match="at least 1 worker"), dask_client(workers=0):
        pass


def test_metric_on_dask_matches_in_process(threads_client):
    robot = kinetree.load("planar_3r")
    expected = workspace(robot, samples=150_000, resolution=0.1, seed=3, metric="planar")
    got = workspace(robot, samples=150_000, resolution=0.1, seed=3, metric="planar", client=threads_client,
                    chunk_size=20_000)
    _same(got, expected)
    assert got.metric == expected.metric and np.array_equal(got.cell_metric_max, expected.cell_metric_max)
