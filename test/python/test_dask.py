"""proxima.dask.estimate_many on a local cluster of two worker processes equals
proxima.estimate run serially, log by log, in the order given."""

import numpy as np
import pytest

import proxima
import proxima.dask
from conftest import read_csv_columns

distributed = pytest.importorskip("dask.distributed")


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    with distributed.Client(cluster) as c:
        yield c
    cluster.close()


def test_three_logs_on_two_workers_equal_the_serial_results(client, logs, tmp_path):
    paths = [logs[2], logs[0], logs[1]]  # not in file order: results follow the paths
    results = proxima.dask.estimate_many(paths, client=client, output_dir=str(tmp_path),
                                         rate=0)
    serial = [proxima.estimate(p, rate=0) for p in paths]
    assert [r.path for r in results] == paths
    for remote, local in zip(results, serial):
        assert isinstance(remote, proxima.Estimate)
        np.testing.assert_array_equal(remote.table.to_numpy(), local.table.to_numpy())
        assert remote.tuning.levels == local.tuning.levels
        assert remote.summary.rms_error == local.summary.rms_error
        # The worker wrote the same table.
        written = read_csv_columns(proxima.dask.output_path(str(tmp_path), remote.path))
        assert list(written) == local.table.columns
        for name, values in written.items():
            np.testing.assert_array_equal(values, local.table[name])
    table = proxima.summary_table(results)
    assert list(table["log"]) == paths
    np.testing.assert_array_equal(table["rms_fx"], [r.summary.rms_error[0] for r in serial])
    assert (table["solver_failures"] == 0).all() and (table["error"] == "").all()


def test_a_bad_log_is_reported_and_the_others_go_on(client, logs, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,x\n0,zero\n")  # no y: the header breaks the schema
    results = proxima.dask.estimate_many([logs[0], str(bad)], client=client, errors="return",
                                         tune=False)
    assert isinstance(results[0], proxima.Estimate)
    failure = results[1]
    assert isinstance(failure, proxima.dask.EstimateFailure)
    assert isinstance(failure.error, proxima.InputError)
    assert failure.error.file == str(bad) and failure.error.line == 1
    table = proxima.summary_table(results)
    assert table["error"][0] == "" and str(bad) in table["error"][1]
    with pytest.raises(proxima.InputError):
        proxima.dask.estimate_many([str(bad)], client=client)


def test_bad_options_fail_before_any_task(client, logs):
    with pytest.raises(TypeError, match="unknown option"):
        proxima.dask.estimate_many(logs, client=client, speed=2)
    with pytest.raises(ValueError, match="rate"):
        proxima.dask.estimate_many(logs, client=client, rate=-2)
