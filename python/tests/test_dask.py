"""The Dask example (python/examples/dask_monte_carlo.py) on a LocalCluster of 2 worker
processes, at a small size: its table equals the in-process run exactly."""

import importlib.util
import sys

import pandas as pd
import pytest

from conftest import REPO

distributed = pytest.importorskip("dask.distributed")


@pytest.fixture(scope="module")
def example():
    """The example as the module `dask_monte_carlo`."""
    path = REPO / "python" / "examples" / "dask_monte_carlo.py"
    spec = importlib.util.spec_from_file_location("dask_monte_carlo", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def test_dask_equals_local(example):
    n_cases, batch = 40, 7  # an uneven partition: the rows must not depend on it
    text = (REPO / "examples" / "models" / "paper_rotor.toml").read_text()
    local = example.run_local(text, n_cases, seed=11, batch=n_cases)
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    with cluster, distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        # The workers import the example's functions by name, as the test's process does.
        client.upload_file(example.__file__)
        remote = example.run_on(client, text, n_cases, seed=11, batch=batch)
    assert len(remote) == n_cases and remote["case"].tolist() == list(range(n_cases))
    assert (remote["error"] == "").all()
    pd.testing.assert_frame_equal(remote, local, check_exact=True)
    # Another seed draws other parameters.
    assert not example.run_local(text, 3, seed=12).equals(local.head(3))
