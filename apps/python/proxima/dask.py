"""proxima over a Dask ``distributed`` cluster: one log per task.

    from dask.distributed import Client
    import proxima.dask
    client = Client("tcp://scheduler:8786")        # or Client(): a local cluster
    results = proxima.dask.estimate_many(paths, client=client, mass=1.5)
    table = proxima.summary_table(results)

The paths must be readable where the workers run (a shared file system); with
``output_dir=`` each estimate is written there as CSV by the worker that made it.
"""

import os

import proxima
from proxima import EstimateFailure


def output_path(output_dir, path):
    """Where estimate_many (and proxima batch) write a log's estimate: DIR/STEM.estimate.csv."""
    stem = os.path.splitext(os.path.basename(path))[0]
    return os.path.join(output_dir, stem + ".estimate.csv")


def estimate_one(path, options, output_dir=None, errors="raise"):
    """proxima.estimate on one path (the task each worker runs)."""
    try:
        # One log per worker: the tuner's own threads would oversubscribe its cores.
        result = proxima.estimate(path, **{"parallel_tuning": False, **options})
    except Exception as error:  # the C++ message travels in the exception
        if errors == "raise":
            raise
        return EstimateFailure(path, error)
    if output_dir is not None and result.table is not None:
        result.table.write_csv(output_path(output_dir, path))
    return result


def estimate_many(paths, client=None, output_dir=None, errors="raise", **options):
    """proxima.estimate over many logs on a Dask cluster, one log per task.

    Returns one result per path, in the order of `paths`, each what proxima.estimate
    returns (errors="return": an EstimateFailure for a log that failed, the others go on;
    errors="raise": the first failure is raised). `client` is a dask.distributed Client
    (default: the current one, or a new local cluster). The options are estimate's.
    """
    from dask.distributed import Client, default_client

    if errors not in ("raise", "return"):
        raise ValueError(f"errors: '{errors}' is not 'raise' or 'return'")
    proxima.estimate_options(**options).validate()  # bad options fail here, not on a worker
    if client is None:
        try:
            client = default_client()
        except ValueError:
            client = Client()
    paths = [os.fspath(p) for p in paths]
    if output_dir is not None:
        os.makedirs(output_dir, exist_ok=True)
    # pure=False: a log is estimated once per call, even when listed twice.
    futures = [
        client.submit(estimate_one, path, options, output_dir, errors, pure=False)
        for path in paths
    ]
    return client.gather(futures)
