"""The Python module gives what the command line writes: fit(), simulate() and crash() equal
`smacfit fit --json`, `simulate --json` and `crash --json` bit for bit (a fit apart from its
wall time), check()'s warnings are `check --json`'s, and a bad case raises with the lines the
command prints."""

import json
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(__file__))
import support  # noqa: E402

import smacfit  # noqa: E402


# A car with a measured front crush profile whose fourth station (line 14, column 41) has no unit
# among stations in inches (as tests/cli/unit_hints_test.cpp writes it).
CRUSH_WITHOUT_A_UNIT = """format: smacfit/1
name: hint
vehicles:
  - id: V1
    mass: 1500
    yaw_inertia: 2500
    geometry: {length: 4.5, width: 1.8, cg_to_front: 2.2, wheelbase: 2.7, cg_to_front_axle: 1.2, track: 1.5}
    structure: {kv: 1.0e6}
start:
  V1: {speed: 10}
evidence:
  crush:
    - {vehicle: V1, side: front, width: "70 in", offset: 0,
       depths: ["0 in", "3 in", "8 in", 1, "5 in", "1 in"]}
"""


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

    def test_check_gives_the_warnings_of_the_command(self):
        # The fourth crush station written `1` among stations in inches: read as 1 m, within
        # the range, so the case passes and `check` warns of it (tools/case/unit_hints.h).
        path = support.write(self.directory.name, "hint.yaml", CRUSH_WITHOUT_A_UNIT)
        from_command = self.command_json("check", path)["warnings"]
        from_python = smacfit.check(path)["warnings"]
        self.assertEqual(from_python, from_command)
        self.assertEqual(len(from_python), 1, from_python)
        warning = from_python[0]
        self.assertEqual(set(warning), {"file", "line", "column", "field", "message"})
        self.assertEqual(warning["file"], path)
        self.assertEqual(warning["field"], "evidence.crush[0].depths[3]")
        self.assertEqual((warning["line"], warning["column"]), (14, 41))
        self.assertIn("did you mean 1 in?", warning["message"])
        # The printed warning is the same one, located.
        status, out, err = support.run_smacfit("check", path)
        self.assertEqual(status, 0, err)
        self.assertIn(f"{path}:14:41: evidence.crush[0].depths[3]: {warning['message']}", out)
        # A case without one has none.
        self.assertEqual(smacfit.check(support.bundled_case("ricsac-08.yaml"))["warnings"], [])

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
