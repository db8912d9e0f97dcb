"""The Dask example (python/examples/dask_monte_carlo.py) on a LocalCluster of 2 worker
processes, at a small size: its table equals the in-process run exactly."""

import importlib.util

import pandas as pd
import pytest

from conftest import REPO

distributed = pytest.importorskip("dask.distributed")


@pytest.fixture(scope="module")
def example():
    """The example as a module."""
    path = REPO / "python" / "examples" / "dask_monte_carlo.py"
    spec = importlib.util.spec_from_file_location("dask_monte_carlo", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_dask_equals_local(example):
    n_cases = 40
    local = example.run_local(example.SPEC, n_cases)
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    with cluster, distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        # An uneven partition into tasks: the rows must not depend on it.
        remote = example.run_on(client, example.SPEC, n_cases, batch=7)
    assert remote["case"].tolist() == list(range(n_cases))
    assert (remote["error"] == "").all()
    pd.testing.assert_frame_equal(remote, local, check_exact=True)
