"""A package without its compiled module says so and how to build it, instead of Python's
"partially initialized module ... circular import" (the package directory of a fresh clone, or
of a build of the program only, is importable but has no _smacfit)."""

import importlib.machinery
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(__file__))
import support  # noqa: E402

PACKAGE_SOURCES = os.path.join(support.SOURCE_DIR, "tools", "python", "smacfit")


def import_package(directory):
    """Imports the package in directory/smacfit in a fresh interpreter: (exit status, stderr)."""
    environment = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    environment["PYTHONPATH"] = directory
    done = subprocess.run([sys.executable, "-c", "import smacfit"], cwd=directory,
                          env=environment, capture_output=True, text=True)
    return done.returncode, done.stderr


def pure_python_package(directory):
    """The package's Python files, without any _smacfit*.so, in directory/smacfit."""
    package = os.path.join(directory, "smacfit")
    shutil.copytree(PACKAGE_SOURCES, package,
                    ignore=shutil.ignore_patterns("_smacfit*", "__pycache__"))
    return package


class UnbuiltPackageTest(unittest.TestCase):
    def test_a_package_without_its_module_says_it_is_not_built_and_how_to_build_it(self):
        with tempfile.TemporaryDirectory() as directory:
            package = pure_python_package(directory)
            status, stderr = import_package(directory)
            self.assertNotEqual(status, 0)
            last_line = stderr.strip().splitlines()[-1]
            self.assertIn("ImportError: smacfit: module not built", last_line)
            self.assertIn(f"smacfit._smacfit is missing from {package}", last_line)
            self.assertIn("bash tools/scripts/build.sh smacfit_python", last_line)
            self.assertIn("cmake --build build --target smacfit_python", last_line)
            self.assertNotIn("circular import", stderr)

    def test_a_module_built_for_another_python_is_named_with_this_interpreter(self):
        with tempfile.TemporaryDirectory() as directory:
            package = pure_python_package(directory)
            other = "_smacfit.cpython-39-x86_64-linux-gnu.so"
            open(os.path.join(package, other), "wb").close()
            status, stderr = import_package(directory)
            self.assertNotEqual(status, 0)
            last_line = stderr.strip().splitlines()[-1]
            self.assertIn(f"({other}) was built for another Python", last_line)
            self.assertIn(f"-DPython_EXECUTABLE={sys.executable}", last_line)
            self.assertNotIn("circular import", stderr)

    def test_a_module_for_this_python_that_fails_to_load_keeps_the_loaders_error(self):
        with tempfile.TemporaryDirectory() as directory:
            package = pure_python_package(directory)
            broken = "_smacfit" + importlib.machinery.EXTENSION_SUFFIXES[0]
            with open(os.path.join(package, broken), "wb") as out:
                out.write(b"not a shared object")
            status, stderr = import_package(directory)
            self.assertNotEqual(status, 0)
            self.assertNotIn("module not built", stderr)
            self.assertIn(broken, stderr)  # the dynamic loader's message names the file


if __name__ == "__main__":
    unittest.main(verbosity=2)
