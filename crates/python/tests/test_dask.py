"""fdcert.dask on a LocalCluster of two worker processes: a sharded exact pitot step
and a threshold sweep equal the single-process results bit for bit."""

from __future__ import annotations

import pytest

distributed = pytest.importorskip("dask.distributed", reason="the dask extra (pip install fdcert[dask])")

import fdcert
import fdcert.dask
from conftest import EXAMPLES, same_bits


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    with distributed.Client(cluster) as c:
        yield c
    cluster.close()


def test_sharded_exact_pitot_step_equals_the_single_process_one(client):
    # One exact step of the pitot example (ℓ = 2, superposition): 4801² failure-time pairs.
    spec = str(EXAMPLES / "pitot.toml")
    import tomllib

    with open(spec, "rb") as f:
        exact = tomllib.load(f)
    exact.pop("bound")
    exact["horizon"] = 4800
    whole = fdcert.analyze(exact, at=[4800])
    sharded = fdcert.dask.analyze(client, exact, shards=5, at=[4800])
    same_bits(sharded, whole)
    assert sharded["precision"] == "exact"


def test_threshold_sweep_equals_single_calls(client):
    thresholds = [4.0, 4.5, 5.0, 5.5, 6.0]
    cells = fdcert.dask.sweep(client, "duplex", {"threshold": thresholds}, f_over_sigma=3.5)
    assert [c["cell"] for c in cells] == [{"threshold": h} for h in thresholds]
    for c, h in zip(cells, thresholds):
        same_bits(c["result"], fdcert.duplex(f_over_sigma=3.5, threshold=h))


def test_spec_sweep_sets_values_inside_the_spec(client):
    path = EXAMPLES / "certify_iid.toml"
    cells = fdcert.dask.sweep(client, "certify", {"spec.decision.threshold": [4.0, 5.0]}, spec=path)
    import tomllib

    with open(path, "rb") as f:
        spec = tomllib.load(f)
    for c in cells:
        spec["decision"]["threshold"] = c["cell"]["spec.decision.threshold"]
        same_bits(c["result"], fdcert.certify(spec))
    with pytest.raises(fdcert.FdcertError, match="command"):
        fdcert.dask.sweep(client, "rm", {"x": [1]})


def test_sharded_validation_equals_the_single_process_one(client):
    path = EXAMPLES / "certify_ar1.toml"
    whole = fdcert.certify(path, validate=8000, seed=4)
    same_bits(fdcert.dask.validate(client, path, 8000, seed=4, shards=3), whole)
    assert whole["validation"]["seed"] == 4
