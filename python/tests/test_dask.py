"""The Dask example (examples/dask_candidates.py) on a LocalCluster of two worker processes: 2,000
mixed candidate grasps in chunks, each chunk one Batch.solve in a worker, equal bit for bit to
one Batch.solve over all grasps in this process."""

import numpy as np
import pytest

import graspforce as gf
from paper import example
from test_batch import bits

distributed = pytest.importorskip(
    "distributed", reason="dask distributed is not installed (pip install './python[dask]')"
)


def test_a_local_cluster_evaluates_the_candidates_as_one_process_does():
    dask_candidates = example("dask_candidates")
    grasps = dask_candidates.candidates(2000, 7)
    options = gf.options(max_normal_force=10.0)
    alone = dask_candidates.evaluate_locally(grasps, 1, options)
    statuses = list(alone.statuses)
    assert statuses.count(gf.Status.OK) >= 200 and statuses.count(gf.Status.INFEASIBLE) >= 200
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        with distributed.get_task_stream(client) as stream:
            spread = dask_candidates.evaluate(client, grasps, 150, 1, options)
        # 14 chunks, and both workers took some.
        chunks = [t for t in stream.data if t["key"].startswith("solve_chunk")]
        assert len(chunks) == 14 and len({t["worker"] for t in chunks}) == 2
    assert np.array_equal(spread.statuses, alone.statuses)
    assert np.array_equal(bits(spread.force_norms), bits(alone.force_norms))
    assert np.array_equal(spread.force_offsets, alone.force_offsets)
    assert np.array_equal(bits(spread.forces), bits(alone.forces))


def test_the_example_runs_as_a_script():
    dask_candidates = example("dask_candidates")
    assert dask_candidates.main(["--grasps", "300", "--chunk", "100"]) == 0
