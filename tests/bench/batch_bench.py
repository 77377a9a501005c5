"""Throughput of many cases and of a long Monte Carlo run: `smacfit batch` with --jobs 1 and 2,
smacfit.dask.batch on a LocalCluster of two worker processes, and a Monte Carlo run locally
and on the cluster; with the cluster's overhead per task. Not a test: run it by hand.

    PYTHONPATH=build/python /usr/bin/python3 tests/bench/batch_bench.py [--samples 1000]

Prints a Markdown table (tools/python/python.md has the figures of this machine).
"""

import argparse
import glob
import os
import statistics
import subprocess
import sys
import tempfile
import time

import smacfit
import smacfit.dask

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# The bench case of the Monte Carlo run: one car braked to one rest item, its speed unknown
# (a re-fit of about 40 simulations per sample; tests/data/straight-braking.yaml).
with open(os.path.join(ROOT, "tests", "data", "straight-braking.yaml"), encoding="utf-8") as case:
    BRAKING = case.read()


def fitted_bundled_cases():
    """The bundled cases that have a fit section (the others are not fitted by a batch)."""
    cases = []
    for path in sorted(glob.glob(os.path.join(ROOT, "cases", "*.yaml"))):
        try:
            if smacfit.check(path)["has_fit_section"]:
                cases.append(path)
        except smacfit.CaseError:
            pass
    return cases


def timed(function):
    started = time.perf_counter()
    value = function()
    return time.perf_counter() - started, value


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1000, help="Monte Carlo samples")
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "tools", "smacfit"))
    parser.add_argument("--bundled-samples", type=int, default=40,
                        help="Monte Carlo samples of RICSAC 3 (0: none)")
    parser.add_argument("--skip-batch", action="store_true", help="only the Monte Carlo run")
    arguments = parser.parse_args()

    from distributed import Client, LocalCluster

    rows = []
    cases = fitted_bundled_cases()
    with tempfile.TemporaryDirectory() as work:
        braking = os.path.join(work, "braking.yaml")
        with open(braking, "w", encoding="utf-8") as out:
            out.write(BRAKING)
        if not arguments.skip_batch:
            for jobs in (1, 2):
                seconds, _ = timed(
                    lambda: subprocess.run(
                        [arguments.binary, "batch", *cases, "--out", os.path.join(work, f"jobs{jobs}"),
                         "--jobs", str(jobs), "--rerun"],
                        check=False, capture_output=True,
                    )
                )
                rows.append((f"`smacfit batch --jobs {jobs}`, {len(cases)} bundled cases",
                             f"{seconds:.1f} s", f"{len(cases) / seconds:.3f} cases/s"))
        with LocalCluster(n_workers=2, processes=True, threads_per_worker=1, host="127.0.0.1",
                          dashboard_address=None, silence_logs=40) as cluster, Client(cluster) as client:
            # The cost of a task that does nothing: the cluster's overhead per task.
            client.gather(client.map(abs, range(-20, 0), pure=False))
            count = 400
            seconds, _ = timed(lambda: client.gather(client.map(abs, range(-count, 0), pure=False)))
            per_task = seconds / count
            latencies = []
            for value in range(20):
                started = time.perf_counter()
                client.submit(abs, -value, pure=False).result()
                latencies.append(time.perf_counter() - started)
            rows.append(("cluster overhead per task (400 empty tasks mapped)",
                         f"{per_task * 1e3:.2f} ms", "throughput"))
            rows.append(("cluster round trip of one task (submit, result)",
                         f"{statistics.median(latencies) * 1e3:.2f} ms", "median of 20"))
            if not arguments.skip_batch:
                seconds, entries = timed(
                    lambda: smacfit.dask.gather(smacfit.dask.batch(cases, client)))
                assert all(e["result"] is not None for e in entries)
                rows.append((f"`smacfit.dask.batch`, {len(cases)} bundled cases, 2 workers",
                             f"{seconds:.1f} s", f"{len(cases) / seconds:.3f} cases/s"))
            n = arguments.samples
            local_seconds, local = timed(lambda: smacfit.fit(braking, monte_carlo=n))
            rows.append((f"Monte Carlo {n} samples, local, 1 thread", f"{local_seconds:.1f} s",
                         f"{n / local_seconds:.0f} samples/s"))
            local2_seconds, _ = timed(lambda: smacfit.fit(braking, monte_carlo=n, threads=2))
            rows.append((f"Monte Carlo {n} samples, local, 2 threads", f"{local2_seconds:.1f} s",
                         f"{n / local2_seconds:.0f} samples/s"))
            spread_seconds, spread = timed(
                lambda: smacfit.dask.monte_carlo(braking, n, client).result())
            rows.append((f"Monte Carlo {n} samples, 2 workers (8 tasks)", f"{spread_seconds:.1f} s",
                         f"{n / spread_seconds:.0f} samples/s"))
            same = [u["p50"] for u in local["unknowns"]] == [u["p50"] for u in spread["unknowns"]]
            rows.append(("cluster percentiles equal the local ones", str(same), ""))
            if arguments.bundled_samples > 0:
                m = arguments.bundled_samples
                ricsac = os.path.join(ROOT, "cases", "ricsac-03.yaml")
                local_seconds, local = timed(lambda: smacfit.fit(ricsac, monte_carlo=m, threads=2))
                rows.append((f"RICSAC 3 fit + Monte Carlo {m} samples, local, 2 threads",
                             f"{local_seconds:.1f} s", f"{m / local_seconds:.2f} samples/s"))
                spread_seconds, spread = timed(
                    lambda: smacfit.dask.monte_carlo(ricsac, m, client, threads=2).result())
                rows.append((f"RICSAC 3 fit + Monte Carlo {m} samples, 2 workers",
                             f"{spread_seconds:.1f} s", f"{m / spread_seconds:.2f} samples/s"))
                same = [u["p50"] for u in local["unknowns"]] == [u["p50"] for u in spread["unknowns"]]
                rows.append(("RICSAC 3: cluster percentiles equal the local ones", str(same), ""))
    print("| what | time | rate |")
    print("| --- | --- | --- |")
    for row in rows:
        print("| " + " | ".join(row) + " |")
    print(f"\n{os.cpu_count()} cores; Python {sys.version.split()[0]}")


if __name__ == "__main__":
    main()
