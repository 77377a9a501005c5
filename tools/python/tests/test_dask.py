"""smacfit on a Dask cluster of two worker processes on loopback: a batch gives the local
results, a Monte Carlo run spread over the workers (in any number of chunks) gives the local
percentiles exactly."""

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
        entries = smacfit.dask.batch(cases, self.client, monte_carlo=4)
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
        entries = smacfit.dask.batch(cases, self.client, monte_carlo=3)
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
            spread = smacfit.dask.monte_carlo(self.braking, 30, self.client, chunks=chunks)
            self.assertEqual(support.without_wall_time(spread), support.without_wall_time(local))
        speed = local["unknowns"][0]
        self.assertLess(speed["p05"], speed["p50"])
        self.assertLess(speed["p50"], speed["p95"])
        self.assertEqual(local["monte_carlo"]["samples"], 30)

    def test_a_bad_case_raises_before_any_task(self):
        with self.assertRaises(smacfit.CaseError):
            smacfit.dask.monte_carlo(self.bad, 10, self.client)


if __name__ == "__main__":
    unittest.main(verbosity=2)
