"""Ctrl-C stops a running smacfit.fit within a fraction of a second: KeyboardInterrupt and no
result, in the search and in the posterior's sampler alike. Each fit runs in a child
interpreter that is sent SIGINT, as a terminal's Ctrl-C sends it, a second after it began."""

import os
import signal
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(__file__))
import support  # noqa: E402

CHILD = r"""
import sys, time
import smacfit
loaded = smacfit.load_case(sys.argv[1])
print("started", flush=True)
began = time.monotonic()
result = None
try:
    result = smacfit.fit(loaded, threads=int(sys.argv[3]), posterior=int(sys.argv[2]))
except KeyboardInterrupt:
    print(f"KeyboardInterrupt after {time.monotonic() - began:.3f} s; result {result}", flush=True)
    sys.exit(0)
print(f"finished after {time.monotonic() - began:.3f} s", flush=True)
"""

# Within this of the signal the child has raised KeyboardInterrupt and exited (the fit itself
# stops within one simulation; the rest is the interpreter's exit).
MAX_SECONDS_AFTER_SIGNAL = 1.0


class InterruptTest(unittest.TestCase):
    def interrupt(self, case, posterior, threads=1):
        child = subprocess.Popen(
            [sys.executable, "-c", CHILD, case, str(posterior), str(threads)],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            stdin=subprocess.DEVNULL,
            text=True,
        )
        try:
            self.assertEqual(child.stdout.readline().strip(), "started")
            time.sleep(1.0)
            sent = time.monotonic()
            child.send_signal(signal.SIGINT)
            out, err = child.communicate(timeout=60)
            after = time.monotonic() - sent
        finally:
            if child.poll() is None:
                child.kill()
                child.wait()
        self.assertEqual(child.returncode, 0, err)
        self.assertTrue(out.startswith("KeyboardInterrupt after"), out + err)
        self.assertIn("result None", out)
        self.assertLess(after, MAX_SECONDS_AFTER_SIGNAL, out)

    def test_ctrl_c_stops_the_search(self):
        # RICSAC 1's search takes several seconds: the signal comes in the middle of it.
        self.interrupt(support.bundled_case("ricsac-01.yaml"), 0)

    def test_ctrl_c_stops_the_search_on_two_threads(self):
        self.interrupt(support.bundled_case("ricsac-01.yaml"), 0, threads=2)

    def test_ctrl_c_stops_the_posterior(self):
        # The search of this one-unknown case is done in a fraction of a second; a million
        # posterior samples then take minutes.
        case = os.path.join(support.SOURCE_DIR, "tests", "data", "straight-braking.yaml")
        self.interrupt(case, 1000000)


if __name__ == "__main__":
    unittest.main(verbosity=2)
