"""What the Python tests share: the paths of the build under test and small cases."""

import os
import subprocess

import numpy

SOURCE_DIR = os.environ.get("SMACFIT_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SMACFIT_BINARY = os.environ.get("SMACFIT_BINARY", "smacfit")


def bundled_case(name):
    return os.path.join(SOURCE_DIR, "cases", name)


# One car braked on all wheels at 0.8 from 10 m/s, one rest item; the unknown is the speed
# (tests/cli/fit_cli_test.cpp): a fit of a fraction of a second.
STRAIGHT_BRAKING = """format: smacfit/1
name: straight braking, one rest item
vehicles:
  - id: V1
    mass: 1500
    yaw_inertia: 2500
    geometry: {length: 4.6, width: 1.8, cg_to_front: 2.1, wheelbase: 2.7, cg_to_front_axle: 1.2,
               track: 1.5}
    controls:
      brake: {all: [[0, 0.8]]}
start:
  V1: {x: 0, y: 0, heading: 0, speed: 10}
simulation:
  max_time: 10
evidence:
  rest:
    - {vehicle: V1, x: 14.0, y: 0.6, heading: 15, sigma: {position: 0.3, heading: 5}}
fit:
  unknowns:
    - {name: V1.speed, min: 0, max: 40}
  starts: 2
  model_uncertainty: {nuisance: none}
"""


def write(directory, name, text):
    path = os.path.join(directory, name)
    with open(path, "w", encoding="utf-8") as out:
        out.write(text)
    return path


def run_smacfit(*arguments):
    """Runs the command line; returns (exit status, stdout, stderr)."""
    done = subprocess.run(
        [SMACFIT_BINARY, *arguments], capture_output=True, text=True, stdin=subprocess.DEVNULL
    )
    return done.returncode, done.stdout, done.stderr


def plain(value):
    """A result with its numpy arrays as lists, as json.load gives it."""
    if isinstance(value, dict):
        return {key: plain(item) for key, item in value.items()}
    if isinstance(value, list):
        return [plain(item) for item in value]
    if isinstance(value, numpy.ndarray):
        return value.tolist()
    return value


def without_wall_time(result):
    """A fit result without its wall time (the one field that differs between runs)."""
    result = plain(result)
    result["run"].pop("wall_seconds", None)
    return result
