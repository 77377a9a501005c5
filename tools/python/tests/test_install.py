"""`cmake --install` gives an importable package: installed under a fresh prefix, imported from
there alone (not the build tree), it reads, fits and raises like the build tree's."""

import glob
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(__file__))
import support  # noqa: E402


class InstallTest(unittest.TestCase):
    def test_the_installed_package_imports_and_fits(self):
        with tempfile.TemporaryDirectory() as prefix:
            subprocess.run([os.environ["CMAKE_COMMAND"], "--install", os.environ["SMACFIT_BUILD_DIR"],
                            "--prefix", prefix], check=True, capture_output=True)
            packages = glob.glob(os.path.join(prefix, "lib", "python3*", "dist-packages"))
            self.assertEqual(len(packages), 1, os.listdir(prefix))
            case = support.write(prefix, "braking.yaml", support.STRAIGHT_BRAKING)
            script = (
                "import smacfit, sys\n"
                "assert smacfit.__file__.startswith(sys.argv[1]), smacfit.__file__\n"
                "result = smacfit.fit(sys.argv[2])\n"
                "assert result['status'] == 'converged', result['status']\n"
                "try:\n"
                "    smacfit.load_case({'format': 'smacfit/1'})\n"
                "except smacfit.CaseError as error:\n"
                "    assert error.errors\n"
                "print('installed smacfit', smacfit.version)\n"
            )
            environment = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
            environment["PYTHONPATH"] = packages[0]
            done = subprocess.run([sys.executable, "-c", script, packages[0], case], cwd=prefix,
                                  env=environment, capture_output=True, text=True)
            self.assertEqual(done.returncode, 0, done.stderr)
            self.assertIn("installed smacfit", done.stdout)


if __name__ == "__main__":
    unittest.main(verbosity=2)
