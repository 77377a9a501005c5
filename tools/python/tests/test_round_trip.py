"""The Python module gives what the command line writes: fit(), simulate() and crash() equal
`smacfit fit --json`, `simulate --json` and `crash --json` bit for bit (a fit apart from its
wall time), and a bad case raises with the lines the command prints."""

import json
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(__file__))
import support  # noqa: E402

import smacfit  # noqa: E402


class RoundTripTest(unittest.TestCase):
    def setUp(self):
        self.directory = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.directory.cleanup()

    def command_json(self, *arguments):
        out = os.path.join(self.directory.name, "out.json")
        status, _, err = support.run_smacfit(*arguments, "--json", out)
        self.assertIn(status, (0, 3), err)
        with open(out, encoding="utf-8") as result:
            return json.load(result)

    def assert_fit_round_trips(self, path, *options, **keywords):
        from_command = self.command_json("fit", path, *options)
        from_python = smacfit.fit(path, **keywords)
        self.assertEqual(support.without_wall_time(from_python),
                         support.without_wall_time(from_command))

    def test_fit_of_a_bundled_staged_collision_equals_the_command(self):
        self.assert_fit_round_trips(support.bundled_case("ricsac-03.yaml"), "--threads", "2",
                                    threads=2)

    def test_fit_with_monte_carlo_equals_the_command(self):
        path = support.write(self.directory.name, "braking.yaml", support.STRAIGHT_BRAKING)
        self.assert_fit_round_trips(path, "--monte-carlo", "12", monte_carlo=12)

    def test_simulate_and_crash_equal_the_command(self):
        for name in ("ricsac-01.yaml", "tractor-trailer-side-impact.yaml"):
            path = support.bundled_case(name)
            self.assertEqual(support.plain(smacfit.simulate(path, history=True)),
                             self.command_json("simulate", path))
        path = support.bundled_case("ricsac-08.yaml")
        self.assertEqual(smacfit.crash(path), self.command_json("crash", path))

    def test_a_bad_case_raises_with_the_lines_the_command_prints(self):
        with open(support.bundled_case("ricsac-01.yaml"), encoding="utf-8") as text:
            case = text.read().replace("mass: ", "mass: -", 1)
        path = support.write(self.directory.name, "bad.yaml", case)
        status, out, err = support.run_smacfit("fit", path)
        self.assertEqual(status, 2)
        self.assertEqual(out, "")
        with self.assertRaises(smacfit.CaseError) as raised:
            smacfit.fit(path)
        self.assertEqual(raised.exception.errors, err.splitlines()[:-1])


if __name__ == "__main__":
    unittest.main(verbosity=2)
