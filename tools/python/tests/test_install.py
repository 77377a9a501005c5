"""`cmake --install` gives a working installation: under a fresh prefix, the installed program
checks an installed case, and the installed package, imported from there alone (not the build
tree), reads, checks, fits and raises like the build tree's. Under /usr (staged with DESTDIR, as
cpack does) the package goes where Debian's own Python packages are."""

import glob
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(__file__))
import support  # noqa: E402


def install(prefix, destdir=None):
    environment = dict(os.environ)
    if destdir:
        environment["DESTDIR"] = destdir
    subprocess.run([os.environ["CMAKE_COMMAND"], "--install", os.environ["SMACFIT_BUILD_DIR"],
                    "--prefix", prefix], check=True, capture_output=True, env=environment)


def run_python(script, python_path, *arguments, cwd):
    """Runs script in a fresh interpreter that sees only python_path (not the build tree)."""
    environment = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    environment["PYTHONPATH"] = python_path
    return subprocess.run([sys.executable, "-c", script, python_path, *arguments], cwd=cwd,
                          env=environment, capture_output=True, text=True)


class InstallTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        cls.prefix = cls.directory.name
        install(cls.prefix)
        cls.packages = glob.glob(os.path.join(cls.prefix, "lib", "python3*", "dist-packages"))

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    def test_the_python_package_goes_to_the_versioned_dist_packages_under_another_prefix(self):
        version = f"python{sys.version_info[0]}.{sys.version_info[1]}"
        self.assertEqual(self.packages, [os.path.join(self.prefix, "lib", version, "dist-packages")])

    def test_the_installed_program_checks_an_installed_case(self):
        program = os.path.join(self.prefix, "bin", "smacfit")
        case = os.path.join(self.prefix, "share", "smacfit", "cases", "ricsac-01.yaml")
        done = subprocess.run([program, "check", case], capture_output=True, text=True)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("ricsac-01.yaml", done.stdout + done.stderr)
        installed = subprocess.run([program, "--version"], capture_output=True, text=True)
        built = subprocess.run([support.SMACFIT_BINARY, "--version"], capture_output=True, text=True)
        self.assertEqual(installed.returncode, 0, installed.stderr)
        self.assertEqual(installed.stdout, built.stdout)
        self.assertRegex(installed.stdout, r"^\d+\.\d+\.\d+")

    def test_the_documents_and_every_bundled_case_are_installed_and_nothing_to_build_with(self):
        documents = os.path.join(self.prefix, "share", "doc", "smacfit")
        for document in ["README.md", "LICENSE", "copyright", "cases/case-format.md",
                         "fit/fit.md", "core/engine.md", "tools/cli/batch.md",
                         "tools/python/python.md", "tests/validation.md"]:
            self.assertTrue(os.path.isfile(os.path.join(documents, document)), document)
        bundled = sorted(os.path.basename(p) for p in glob.glob(support.bundled_case("*.yaml")))
        installed = sorted(os.listdir(os.path.join(self.prefix, "share", "smacfit", "cases")))
        self.assertEqual(installed, bundled)
        self.assertFalse(os.path.exists(os.path.join(self.prefix, "include")))
        everything = [os.path.join(d, f) for d, _, files in os.walk(self.prefix) for f in files]
        self.assertEqual([f for f in everything if f.endswith(".a")], [])

    def test_the_installed_package_imports_checks_and_fits(self):
        self.assertEqual(len(self.packages), 1, os.listdir(self.prefix))
        case = support.write(self.prefix, "braking.yaml", support.STRAIGHT_BRAKING)
        installed_case = os.path.join(self.prefix, "share", "smacfit", "cases", "ricsac-01.yaml")
        script = (
            "import smacfit, sys\n"
            "assert smacfit.__file__.startswith(sys.argv[1]), smacfit.__file__\n"
            "checked = smacfit.check(sys.argv[3])\n"
            "assert checked['has_fit_section'], checked\n"
            "assert checked['case'] == sys.argv[3], checked['case']\n"
            "result = smacfit.fit(sys.argv[2])\n"
            "assert result['status'] == 'converged', result['status']\n"
            "try:\n"
            "    smacfit.load_case({'format': 'smacfit/1'})\n"
            "except smacfit.CaseError as error:\n"
            "    assert error.errors\n"
            "print('installed smacfit', smacfit.version)\n"
        )
        done = run_python(script, self.packages[0], case, installed_case, cwd=self.prefix)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("installed smacfit", done.stdout)

    def test_under_usr_the_package_goes_where_debians_own_python_packages_are(self):
        with tempfile.TemporaryDirectory() as destdir:
            install("/usr", destdir=destdir)
            packages = os.path.join(destdir, "usr", "lib", "python3", "dist-packages")
            self.assertEqual(glob.glob(os.path.join(destdir, "usr", "lib", "python3*")),
                             [os.path.join(destdir, "usr", "lib", "python3")])
            self.assertTrue(os.path.isfile(os.path.join(destdir, "usr", "bin", "smacfit")))
            done = run_python("import smacfit; print(smacfit.version)", packages, cwd=destdir)
            self.assertEqual(done.returncode, 0, done.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
