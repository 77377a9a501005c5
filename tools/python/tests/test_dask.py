"""smacfit on a Dask cluster of two worker processes on loopback: a batch gives futures of the
local results (for progress and as_completed, an exception one task's alone), a Monte Carlo run
spread over the workers (in any number of chunks) gives the local percentiles exactly, and a
posterior whose walkers are evaluated on the workers gives the local samples bit for bit."""

import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(__file__))
import support  # noqa: E402

import smacfit  # noqa: E402
import smacfit.dask  # noqa: E402


class DaskTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        from distributed import Client, LocalCluster

        cls.directory = tempfile.TemporaryDirectory()
        cls.cluster = LocalCluster(
            n_workers=2,
            processes=True,
            threads_per_worker=1,
            host="127.0.0.1",
            dashboard_address=None,
            silence_logs=40,
        )
        cls.client = Client(cls.cluster)
        cls.braking = support.write(cls.directory.name, "braking.yaml", support.STRAIGHT_BRAKING)
        faster = support.STRAIGHT_BRAKING.replace("x: 14.0, y: 0.6", "x: 22.0, y: 0.9")
        cls.faster = support.write(cls.directory.name, "faster.yaml", faster)
        cls.bad = support.write(cls.directory.name, "bad.yaml", faster.replace("mass: 1500", "mass: -1"))

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.cluster.close()
        cls.directory.cleanup()

    def test_the_cluster_has_two_worker_processes(self):
        self.assertEqual(len(self.client.scheduler_info()["workers"]), 2)
        pids = set(self.client.run(os.getpid).values())
        self.assertEqual(len(pids), 2)
        self.assertNotIn(os.getpid(), pids)

    def test_a_batch_on_the_cluster_equals_the_local_fits(self):
        cases = [self.braking, self.bad, self.faster]
        futures = smacfit.dask.batch(cases, self.client, monte_carlo=4)
        entries = smacfit.dask.gather(futures)
        self.assertEqual([e["case"] for e in entries], cases)
        self.assertEqual([e["status"] for e in entries], ["converged", "bad_input", "converged"])
        self.assertTrue(any("mass: must be > 0 kg" in line for line in entries[1]["errors"]))
        for entry, path in ((entries[0], self.braking), (entries[2], self.faster)):
            local = smacfit.fit(path, monte_carlo=4)
            self.assertEqual(support.without_wall_time(entry["result"]),
                             support.without_wall_time(local))

    def test_a_batch_on_the_cluster_equals_the_command_line_batch(self):
        import json

        cases = [self.bad, self.braking, self.faster]
        entries = [f.result() for f in smacfit.dask.batch(cases, self.client, monte_carlo=3)]
        out = os.path.join(self.directory.name, "batch")
        status, _, err = support.run_smacfit("batch", *cases, "--out", out, "--monte-carlo", "3")
        self.assertEqual(status, 2, err)
        with open(os.path.join(out, "summary.json"), encoding="utf-8") as summary:
            rows = json.load(summary)["cases"]
        self.assertEqual([r["status"] for r in rows], [e["status"] for e in entries])
        self.assertEqual(rows[0]["errors"], entries[0]["errors"])
        for row, entry in zip(rows[1:], entries[1:]):
            with open(os.path.join(out, row["result"]), encoding="utf-8") as written:
                from_command = json.load(written)
            del from_command["batch"]
            self.assertEqual(support.without_wall_time(entry["result"]),
                             support.without_wall_time(from_command))

    def test_monte_carlo_on_the_cluster_equals_the_local_run(self):
        local = smacfit.fit(self.braking, monte_carlo=30)
        for chunks in (None, 1, 7):
            future = smacfit.dask.monte_carlo(self.braking, 30, self.client, chunks=chunks)
            spread = future.result()
            self.assertEqual(support.without_wall_time(spread), support.without_wall_time(local))
        speed = local["unknowns"][0]
        self.assertLess(speed["p05"], speed["p50"])
        self.assertLess(speed["p50"], speed["p95"])
        self.assertEqual(local["monte_carlo"]["samples"], 30)

    def test_a_bad_case_raises_before_any_task(self):
        with self.assertRaises(smacfit.CaseError):
            smacfit.dask.monte_carlo(self.bad, 10, self.client)
        with self.assertRaises(smacfit.CaseError):
            smacfit.dask.posterior(self.bad, self.client, samples=10)
        missing = os.path.join(self.directory.name, "missing.yaml")
        with self.assertRaises(FileNotFoundError):
            smacfit.dask.posterior(missing, self.client, samples=10)
        for call, name in ((lambda: smacfit.dask.batch([self.braking], self.client, threads=0),
                            "threads"),
                           (lambda: smacfit.dask.monte_carlo(self.braking, -1, self.client),
                            "monte_carlo"),
                           (lambda: smacfit.dask.posterior(self.braking, self.client, samples=0),
                            "samples"),
                           (lambda: smacfit.dask.posterior(self.braking, self.client,
                                                           samples=10, walkers=5),
                            "walkers")):
            with self.assertRaises(ValueError) as raised:
                call()
            self.assertTrue(str(raised.exception).startswith(name + ":"), raised.exception)

    def test_a_batch_gives_futures_for_progress_and_as_completed(self):
        from distributed import Future, as_completed, progress

        missing = os.path.join(self.directory.name, "missing.yaml")
        cases = [self.braking, missing, self.faster, self.bad]
        futures = smacfit.dask.batch(cases, self.client)
        self.assertEqual(len(futures), len(cases))
        self.assertTrue(all(isinstance(f, Future) for f in futures))
        progress(futures, notebook=False)  # a text bar on stdout; returns when all are done
        done = {f.key: f.result() for f in as_completed(futures)}
        self.assertEqual(len(done), len(cases))
        statuses = [done[f.key]["status"] for f in futures]
        self.assertEqual(statuses, ["converged", "bad_input", "converged", "bad_input"])
        self.assertEqual(done[futures[1].key]["errors"], [f"{missing}: no such case file"])
        self.assertEqual(done[futures[0].key]["case"], self.braking)

    def test_an_exception_in_one_task_is_that_tasks_alone(self):
        # Each worker's smacfit.fit raises for the faster case as an unforeseen failure would
        # (one that no entry records): that task's future holds it, the others their results.
        def break_the_faster_case(path):
            import smacfit as worker_smacfit

            original = worker_smacfit.fit

            def fit(case, *arguments, **keywords):
                if worker_smacfit.load_case(case).path == path:
                    raise RuntimeError("the worker broke down")
                return original(case, *arguments, **keywords)

            fit.original = original
            worker_smacfit.fit = fit

        def mend():
            import smacfit as worker_smacfit

            worker_smacfit.fit = getattr(worker_smacfit.fit, "original", worker_smacfit.fit)

        self.client.run(break_the_faster_case, self.faster)
        try:
            futures = smacfit.dask.batch([self.braking, self.faster, self.braking], self.client)
            entries = smacfit.dask.gather(futures)
        finally:
            self.client.run(mend)
        self.assertEqual(futures[1].status, "error")
        self.assertIsInstance(futures[1].exception(), RuntimeError)
        self.assertIsInstance(entries[1], RuntimeError)
        self.assertIn("the worker broke down", str(entries[1]))
        self.assertEqual([entries[0]["status"], entries[2]["status"]], ["converged"] * 2)
        self.assertEqual(support.without_wall_time(entries[0]["result"]),
                         support.without_wall_time(smacfit.fit(self.braking)))

    def test_the_posterior_on_the_cluster_gives_the_local_samples(self):
        import numpy
        from distributed import Future

        case = os.path.join(support.SOURCE_DIR, "tests", "data", "braking-two-unknowns.yaml")
        local = smacfit.fit(case, posterior=240, walkers=8, seed=11)
        for chunks in (None, 3):
            future = smacfit.dask.posterior(case, self.client, samples=240, walkers=8, seed=11,
                                            chunks=chunks)
            self.assertIsInstance(future, Future)
            spread = future.result()
            draws = spread["posterior"]["draws"]
            self.assertEqual(draws.shape, local["posterior"]["draws"].shape)
            self.assertEqual(draws.shape[1], 2)
            self.assertTrue(numpy.array_equal(draws, local["posterior"]["draws"]), chunks)
            self.assertEqual(support.without_wall_time(spread), support.without_wall_time(local))
        self.assertEqual(local["posterior"]["walkers"], 8)
        other = smacfit.dask.posterior(case, self.client, samples=240, walkers=8, seed=12)
        self.assertFalse(numpy.array_equal(other.result()["posterior"]["draws"],
                                           local["posterior"]["draws"]))


if __name__ == "__main__":
    unittest.main(verbosity=2)
