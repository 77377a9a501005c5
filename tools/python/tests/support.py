"""What the Python tests share: the paths of the build under test and small cases."""

import os
import subprocess

import numpy

SOURCE_DIR = os.environ.get("SMACFIT_SOURCE_DIR",
                            os.path.join(os.path.dirname(__file__), "..", "..", ".."))
SMACFIT_BINARY = os.environ.get("SMACFIT_BINARY", "smacfit")


def bundled_case(name):
    return os.path.join(SOURCE_DIR, "cases", name)


# One car braked to one rest item, its speed unknown (tests/data/straight-braking.yaml): a fit
# of a fraction of a second.
with open(os.path.join(SOURCE_DIR, "tests", "data", "straight-braking.yaml"), encoding="utf-8") as case:
    STRAIGHT_BRAKING = case.read()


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
