"""The smacfit Python module: reading, checking, simulating, CRASH3, fitting, reports and the
exceptions, in process."""

import os
import sys
import tempfile
import threading
import time
import unittest

import numpy

sys.path.insert(0, os.path.dirname(__file__))
import support  # noqa: E402

import smacfit  # noqa: E402


class BindingsTest(unittest.TestCase):
    def setUp(self):
        self.directory = tempfile.TemporaryDirectory()
        self.braking = support.write(self.directory.name, "braking.yaml", support.STRAIGHT_BRAKING)

    def tearDown(self):
        self.directory.cleanup()

    def test_a_case_reads_from_a_path_and_from_a_dict(self):
        case = smacfit.load_case(support.bundled_case("ricsac-01.yaml"))
        self.assertIn("RICSAC 1", case.name)
        self.assertEqual(len(case.input_sha256), 64)
        as_dict = {
            "format": "smacfit/1",
            "name": "one car coasting",
            "vehicles": [
                {
                    "id": "V1",
                    "mass": 1500,
                    "yaw_inertia": 2500,
                    "geometry": {"length": 4.6, "width": 1.8, "cg_to_front": 2.1,
                                 "wheelbase": 2.7, "cg_to_front_axle": 1.2, "track": 1.5},
                    "controls": {"brake": {"all": [[0, 0.8]]}},
                }
            ],
            "start": {"V1": {"x": 0, "y": 0, "heading": 0, "speed": "20 mph"}},
        }
        result = smacfit.simulate(as_dict)
        self.assertTrue(result["vehicles"][0]["at_rest"])
        self.assertGreater(result["vehicles"][0]["rest"]["x"], 3.0)
        self.assertNotIn("history", result)

    def test_every_problem_of_a_bad_case_is_in_the_case_error(self):
        bad = {"format": "smacfit/1", "name": "bad", "vehicles": [{"id": "V1", "mass": -5}]}
        with self.assertRaises(smacfit.CaseError) as raised:
            smacfit.load_case(bad, label="bad.json")
        errors = raised.exception.errors
        self.assertGreaterEqual(len(errors), 3)
        self.assertTrue(any(e.startswith("bad.json:") and "vehicles[0].mass: must be > 0 kg" in e
                            for e in errors), errors)
        self.assertTrue(all(e.startswith("bad.json:") for e in errors), errors)
        self.assertIsInstance(raised.exception, ValueError)
        # A path that is there but is no case file is the case's problem (a missing one raises
        # FileNotFoundError: ConventionsTest).
        with self.assertRaises(smacfit.CaseError) as raised:
            smacfit.load_case(self.directory.name)
        self.assertIn("not a regular file", raised.exception.errors[0])

    def test_check_lists_what_would_stop_the_other_commands(self):
        checked = smacfit.check(support.bundled_case("spin-out-gravel-shoulder.yaml"))
        self.assertEqual(len(checked["would_not_run"]["fit"]), 1)
        self.assertIn("evidence: nothing to fit against", checked["would_not_run"]["fit"][0])
        self.assertIn("evidence.crush: no crush evidence", checked["would_not_run"]["crash"][0])
        self.assertIn("spin-out", checked["summary"].lower() + checked["case"])
        self.assertEqual(smacfit.check(self.braking)["would_not_run"]["fit"], [])

    def test_a_case_a_command_refuses_raises_with_the_field_located(self):
        with self.assertRaises(smacfit.CaseError) as raised:
            smacfit.fit(support.bundled_case("spin-out-gravel-shoulder.yaml"))
        self.assertTrue(all("spin-out-gravel-shoulder.yaml" in e for e in raised.exception.errors))

    def test_the_time_history_is_numpy_arrays(self):
        result = smacfit.simulate(support.bundled_case("ricsac-01.yaml"), history=True)
        history = result["history"]
        self.assertIsInstance(history["t"], numpy.ndarray)
        self.assertEqual(history["t"].dtype, numpy.float64)
        for vehicle in history["vehicles"]:
            self.assertIsInstance(vehicle["x"], numpy.ndarray)
            self.assertEqual(vehicle["x"].shape, history["t"].shape)
        self.assertAlmostEqual(history["vehicles"][0]["delta_v"][-1],
                               result["vehicles"][0]["delta_v"], places=3)

    def test_a_runaway_raises_numerical_error(self):
        with open(support.bundled_case("ricsac-01.yaml"), encoding="utf-8") as text:
            case = text.read()
        case = case.replace("V2: {x: 3.89, y: 0.28", "V2: {x: 3.3, y: 0.28", 1)
        for side in ("front", "right"):
            case = case.replace(f"      crash3:\n        {side}:",
                                f"      kv: 1e10\n      crash3:\n        {side}:", 1)
        case = case.replace("restitution: normal", "restitution: elastic")
        path = support.write(self.directory.name, "runaway.yaml", case)
        with self.assertRaises(smacfit.NumericalError):
            smacfit.simulate(path)

    def test_crash_gives_the_crash3_estimate(self):
        result = smacfit.crash(support.bundled_case("ricsac-01.yaml"))
        self.assertEqual(result["command"], "crash")
        self.assertEqual([v["id"] for v in result["vehicles"]], ["V1", "V2"])

    def test_crash_gives_no_estimate_beyond_any_road_vehicles(self):
        # As `smacfit crash` exits 4: RICSAC 1's striking car at 1 kg, its size kept.
        with open(support.bundled_case("ricsac-01.yaml"), encoding="utf-8") as f:
            case = f.read()
        self.assertIn("mass: 2096", case)
        case = case.replace("mass: 2096", "mass: 1").replace("yaw_inertia: 5054", "yaw_inertia: 2")
        path = support.write(self.directory.name, "tiny.yaml", case)
        with self.assertRaisesRegex(smacfit.NumericalError,
                                    "V1: impact speed 7185.95 m/s .* is beyond 150 m/s"):
            smacfit.crash(path)

    def test_a_fit_gives_the_result_object_and_a_residual_table(self):
        result, report = smacfit.fit_with_report(self.braking)
        self.assertEqual(result["command"], "fit")
        self.assertEqual(result["status"], "converged")
        self.assertIn("# smacfit fit", report)
        speed = result["unknowns"][0]
        self.assertEqual(speed["name"], "V1.speed")
        self.assertGreater(speed["value"], 10.0)
        rows = smacfit.residual_table(result)
        self.assertEqual({r["component"] for r in rows} >= {"x", "y"}, True, rows)
        self.assertAlmostEqual(sum(r["share_of_cost"] for r in rows), 1.0, places=9)
        for row in rows:
            self.assertEqual(set(row), {"evidence", "component", "measured", "simulated",
                                        "sigma", "normalized", "share_of_cost"})

    def test_a_seed_changes_the_monte_carlo_draws_and_is_recorded(self):
        one = smacfit.fit(self.braking, monte_carlo=6, seed=3)
        again = smacfit.fit(self.braking, monte_carlo=6, seed=3)
        other = smacfit.fit(self.braking, monte_carlo=6, seed=4)
        self.assertEqual(one["run"]["random_seed"], 3)
        self.assertEqual(support.without_wall_time(one), support.without_wall_time(again))
        self.assertNotEqual(one["unknowns"][0]["p50"], other["unknowns"][0]["p50"])

    def test_the_gil_is_released_while_fitting(self):
        ticks = []
        stop = threading.Event()

        def count():
            while not stop.is_set():
                ticks.append(1)
                time.sleep(0.001)

        counter = threading.Thread(target=count)
        counter.start()
        try:
            while not ticks:
                time.sleep(0.001)
            # A fit of some tenths of a second: with the GIL held the counter could not tick
            # at all until it returned.
            started = len(ticks)
            smacfit.fit(self.braking, monte_carlo=100)
            during = len(ticks) - started
        finally:
            stop.set()
            counter.join()
        self.assertGreater(during, 3)

    def test_report_writes_the_html_page_and_the_diagram(self):
        result = smacfit.fit(self.braking)
        html = os.path.join(self.directory.name, "fit.html")
        svg = os.path.join(self.directory.name, "fit.svg")
        self.assertEqual(smacfit.report(result, html=html, svg=svg), [svg, html])
        with open(html, encoding="utf-8") as page:
            self.assertIn("smacfit-result", page.read())
        with open(svg, encoding="utf-8") as drawing:
            self.assertTrue(drawing.read().lstrip().startswith("<"))
        with self.assertRaises(smacfit.CaseError):
            smacfit.report({"format": "smacfit-result/1"}, html=html)
        with self.assertRaises(ValueError):
            smacfit.report(result)

    def test_fit_with_a_posterior_returns_its_samples_as_an_array(self):
        case = os.path.join(
            os.environ["SMACFIT_SOURCE_DIR"], "tests", "data", "braking-two-unknowns.yaml"
        )
        result = smacfit.fit(case, threads=2, posterior=2000)
        posterior = result["posterior"]
        samples = posterior["draws"]
        self.assertIsInstance(samples, numpy.ndarray)
        kept = posterior["walkers"] * (posterior["steps"] - posterior["burn_in"])
        self.assertEqual(samples.shape, (kept, 2))
        self.assertEqual(posterior["samples"], kept)
        # The array is the summary's: its median is the JSON's median (degrees for the heading).
        for i, unknown in enumerate(posterior["unknowns"]):
            self.assertAlmostEqual(float(numpy.median(samples[:, i])), unknown["median"], places=9)

    def test_a_posterior_run_until_converged_is_the_commands(self):
        # posterior="auto" as `--posterior auto`: ends converged, and says it ran until then.
        result = smacfit.fit(self.braking, threads=2, posterior="auto")
        posterior = result["posterior"]
        self.assertTrue(posterior["converged"], posterior["message"])
        self.assertTrue(posterior["until_converged"])
        self.assertEqual(result["run"]["posterior"], "auto")
        self.assertEqual(posterior["draws"].shape[0], posterior["samples"])

    def test_report_refuses_a_hostile_result_at_once(self):
        result = smacfit.simulate(self.braking, history=True)
        html = os.path.join(self.directory.name, "hostile.html")
        result["history"]["t"] = [1e20] * len(result["history"]["t"])
        started = time.monotonic()
        with self.assertRaises(smacfit.CaseError) as raised:
            smacfit.report(result, html=html)
        self.assertLess(time.monotonic() - started, 5.0)
        self.assertIn("/history/t/0", str(raised.exception))
        nested = []
        for _ in range(200):
            nested = [nested]
        with self.assertRaises(ValueError) as raised:
            smacfit.report({"format": "smacfit-result/1", "scene": {}, "x": nested}, html=html)
        self.assertIn("nested more than 64 levels", str(raised.exception))
        self.assertFalse(os.path.exists(html))

    def test_a_case_pickles_as_its_text(self):
        import pickle

        case = smacfit.load_case(self.braking)
        copy = pickle.loads(pickle.dumps(case))
        self.assertEqual(copy.path, case.path)
        self.assertEqual(copy.input_sha256, case.input_sha256)
        self.assertEqual(copy.text, case.text)


class ConventionsTest(unittest.TestCase):
    """Python's conventions: FileNotFoundError for a missing file, ValueError (or TypeError)
    naming the argument that is wrong, a docstring on every public name."""

    def setUp(self):
        self.directory = tempfile.TemporaryDirectory()
        self.braking = support.write(self.directory.name, "braking.yaml", support.STRAIGHT_BRAKING)

    def tearDown(self):
        self.directory.cleanup()

    def test_a_missing_case_file_raises_file_not_found(self):
        missing = os.path.join(self.directory.name, "no-such-case.yaml")
        for call in (smacfit.load_case, smacfit.check, smacfit.simulate, smacfit.crash,
                     smacfit.fit):
            with self.assertRaises(FileNotFoundError) as raised:
                call(missing)
            self.assertEqual(raised.exception.filename, missing)
            self.assertNotIsInstance(raised.exception, smacfit.CaseError)

    def test_a_bad_argument_is_named_not_blamed_on_the_case(self):
        bad = [
            (dict(threads=0), "threads"),
            (dict(threads=10**6), "threads"),
            (dict(monte_carlo=-1), "monte_carlo"),
            (dict(posterior=-5), "posterior"),
            (dict(seed=-1), "seed"),
            (dict(optimizer="LN_NOPE"), "optimizer"),
            (dict(posterior=100, walkers=3), "walkers"),
            (dict(posterior=100, walkers=0), "walkers"),
        ]
        for arguments, name in bad:
            with self.subTest(**arguments):
                with self.assertRaises(ValueError) as raised:
                    smacfit.fit(self.braking, **arguments)
                self.assertNotIsInstance(raised.exception, smacfit.CaseError)
                self.assertTrue(str(raised.exception).startswith(name + ":"), raised.exception)
                self.assertNotIn(self.braking, str(raised.exception))
        with self.assertRaises(TypeError) as raised:
            smacfit.fit(self.braking, threads="2")
        self.assertTrue(str(raised.exception).startswith("threads:"))
        with self.assertRaises(ValueError) as raised:
            smacfit.crash(self.braking, restitution=1.5)
        self.assertTrue(str(raised.exception).startswith("restitution:"))
        with self.assertRaises(TypeError) as raised:
            smacfit.simulate(self.braking, history="yes")
        self.assertTrue(str(raised.exception).startswith("history:"))

    def test_too_few_walkers_for_the_unknowns_name_walkers(self):
        case = os.path.join(support.SOURCE_DIR, "tests", "data", "braking-two-unknowns.yaml")
        self.assertEqual(len(smacfit.load_case(case).unknowns), 2)
        with self.assertRaises(ValueError) as raised:
            smacfit.fit(case, posterior=100, walkers=2)
        self.assertTrue(str(raised.exception).startswith("walkers:"), raised.exception)
        self.assertIn("2 unknowns", str(raised.exception))

    def test_walkers_choose_the_ensemble_of_the_posterior(self):
        result = smacfit.fit(self.braking, posterior=64, walkers=8)
        self.assertEqual(result["posterior"]["walkers"], 8)
        self.assertEqual(result["posterior"]["draws"].shape[0] % 8, 0)

    def test_every_public_name_has_a_docstring(self):
        import pydoc

        import smacfit.dask

        for module in (smacfit, smacfit.dask):
            for name in module.__all__:
                if name == "version":  # a str: its value is its documentation
                    continue
                value = getattr(module, name)
                with self.subTest(name=f"{module.__name__}.{name}"):
                    self.assertTrue((value.__doc__ or "").strip(), name)
        for attribute in ("path", "name", "input_sha256", "text", "unknowns"):
            self.assertTrue(getattr(smacfit.Case, attribute).__doc__.strip(), attribute)
        text = pydoc.render_doc(smacfit.Case, renderer=pydoc.plaintext)
        self.assertIn("A case read and checked", text)
        self.assertIn("pickles as its text", text)
        self.assertIn("input_sha256", text)


# The fixtures of tests/cli/same_problems_test.cpp: RICSAC 1 with one field broken.
BROKEN_FIELDS = [
    ("zero_mass", "mass: 2096", "mass: 0"),
    ("negative_stiffness", 'A: "624 N/cm"', 'A: "-624 N/cm"'),
    ("heading_not_a_number", "heading: 0, speed: 8.8", "heading: north, speed: 8.8"),
    ("crush_of_an_unknown_vehicle", "{vehicle: V1, side: front", "{vehicle: V9, side: front"),
    ("crush_deeper_than_a_car", "depths: [0.10, 0.14", "depths: [12.10, 0.14"),
    ("unknown_range_upside_down", "{name: V1.speed, min: 0, max: 30}",
     "{name: V1.speed, min: 40, max: 30}"),
    ("a_type_and_a_range_together", "geometry: {length: 5.41, width: 1.96",
     "geometry: {length: long, width: -1.96"),
]


class SameProblemsTest(unittest.TestCase):
    """One place decides whether a case is valid: the module names the same located problems
    as `smacfit check` for the same broken case, whichever function reads it."""

    def test_every_function_names_the_problems_the_command_line_names(self):
        with open(support.bundled_case("ricsac-01.yaml"), encoding="utf-8") as source:
            ricsac = source.read()
        with tempfile.TemporaryDirectory() as directory:
            for name, before, after in BROKEN_FIELDS:
                with self.subTest(name):
                    self.assertIn(before, ricsac)
                    path = support.write(directory, name + ".yaml", ricsac.replace(before, after, 1))
                    status, _, stderr = support.run_smacfit("check", path)
                    self.assertEqual(status, 2, stderr)
                    expected = {line for line in stderr.splitlines() if line.startswith(path + ":")}
                    self.assertTrue(expected, stderr)
                    for function in (smacfit.check, smacfit.simulate, smacfit.fit, smacfit.crash):
                        with self.assertRaises(smacfit.CaseError) as raised:
                            function(path)
                        self.assertEqual(set(raised.exception.errors), expected, function.__name__)


if __name__ == "__main__":
    unittest.main(verbosity=2)
