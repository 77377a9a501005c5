"""smacfit on a Dask cluster (dask.distributed): many cases, or one case's Monte Carlo samples,
spread over the workers of a ``distributed.Client``. The results are those of a local run,
whatever the number of workers: a fit is deterministic, and Monte Carlo sample i draws its
evidence from a generator seeded by the case's seed and i alone. See tools/python/python.md.

    from distributed import Client, LocalCluster
    import smacfit, smacfit.dask

    if __name__ == "__main__":
        with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster) as client:
            results = smacfit.dask.batch(["cases/ricsac-01.yaml", "cases/ricsac-03.yaml"], client)
            mc = smacfit.dask.monte_carlo("cases/ricsac-01.yaml", 1000, client)
"""

import os

import smacfit
from smacfit import _smacfit
from smacfit.errors import CaseError, NumericalError

__all__ = ["batch", "fit_entry", "monte_carlo"]


def _label(case):
    if isinstance(case, smacfit.Case):
        return case.path
    if isinstance(case, (str, os.PathLike)):
        return os.fspath(case)
    return "<dict>"


def fit_entry(case, threads=1, monte_carlo=0, seed=None, optimizer=None):
    """One case of a batch, never raising for the case's own problems: ``{case, status,
    result, errors}`` with status ``converged`` or ``not_converged`` (and the fit's result), or
    ``bad_input`` or ``numerical_failure`` (and the errors, one string each)."""
    try:
        result = smacfit.fit(case, threads, monte_carlo, seed, optimizer)
    except CaseError as error:
        return {"case": _label(case), "status": "bad_input", "result": None, "errors": error.errors}
    except NumericalError as error:
        return {
            "case": _label(case),
            "status": "numerical_failure",
            "result": None,
            "errors": [str(error)],
        }
    return {"case": _label(case), "status": result["status"], "result": result, "errors": []}


def batch(cases, client, threads=1, monte_carlo=0, seed=None, optimizer=None):
    """Fits every case (paths, dicts or Cases) on the cluster, one task per case; returns one
    entry per case, in the order given (see fit_entry). A case that cannot be read is recorded
    as bad input without a task; the others go on."""
    entries = [None] * len(cases)
    futures = {}
    for index, case in enumerate(cases):
        try:
            loaded = smacfit.load_case(case)
        except CaseError as error:
            entries[index] = {
                "case": _label(case),
                "status": "bad_input",
                "result": None,
                "errors": error.errors,
            }
            continue
        futures[index] = client.submit(
            fit_entry, loaded, threads, monte_carlo, seed, optimizer, pure=False
        )
    gathered = client.gather(list(futures.values()))
    for index, entry in zip(futures.keys(), gathered):
        entries[index] = entry
    return entries


def _sample_range(case, best_values, first, count, seed, optimizer):
    return _smacfit.monte_carlo_samples(case, best_values, first, count, seed, optimizer, 1)


def monte_carlo(case, n, client, threads=1, seed=None, optimizer=None, chunks=None):
    """``smacfit.fit(case, monte_carlo=n)`` with the n re-fits spread over the cluster: the
    search runs here (on ``threads`` threads), the samples in ``chunks`` tasks (by default four
    per worker), and the percentiles come from all of them in sample order, so the result equals
    the local one (apart from the wall time) for any number of workers or chunks."""
    loaded = smacfit.load_case(case)
    split = _smacfit.SplitFit(loaded, int(threads), int(n), seed, optimizer or "")
    samples = []
    if not split.failed and n > 0:
        workers = max(1, len(client.scheduler_info().get("workers", {})))
        parts = max(1, min(int(n), int(chunks) if chunks else 4 * workers))
        bounds = [(n * k // parts, n * (k + 1) // parts) for k in range(parts)]
        futures = [
            client.submit(
                _sample_range,
                loaded,
                split.best_values,
                first,
                end - first,
                seed,
                optimizer or "",
                pure=False,
            )
            for first, end in bounds
            if end > first
        ]
        for part in client.gather(futures):
            samples.extend(part)
    out = split.finish(samples)
    return smacfit._with_arrays(out["result"])
