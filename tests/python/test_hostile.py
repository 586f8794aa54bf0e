"""Every public function given NaN, infinities, wrong shapes and wrong
types raises a Python exception, never aborts the interpreter: each call
runs in its own subprocess, whose exit status and last line are checked."""

import os
import subprocess
import sys
import unittest

from support import TASK1

PRELUDE = f"""
import math, sys
import numpy as np
import agrl
TASK1 = {TASK1!r}
P = {{"red": "dist_red < 0.05", "green": "dist_green < 0.05", "blue": "dist_blue < 0.05"}}
F = agrl.parse("F (red & F (green & F blue))", P)
NAMES = ["dist_red", "dist_green", "dist_blue"]
OK = np.zeros((3, 3))
"""

# (call, the exception classes any of which is right)
CASES = [
    ("agrl.robustness(F, OK, NAMES, rho_max=float('nan'))", "ValueError"),
    ("agrl.robustness(F, OK, NAMES, rho_max=0)", "ValueError"),
    ("agrl.robustness(F, OK, NAMES, rho_max=-1)", "ValueError"),
    ("agrl.robustness(F, OK, NAMES, rho_max='big')", "TypeError"),
    ("agrl.robustness(F, np.full((3, 3), np.nan), NAMES)", "ValueError"),
    ("agrl.robustness(F, np.zeros(3), NAMES)", "ValueError"),
    ("agrl.robustness(F, np.zeros((2, 3, 3)), NAMES)", "ValueError"),
    ("agrl.robustness(F, np.zeros((3, 2)), NAMES)", "ValueError"),
    ("agrl.robustness(F, np.zeros((0, 3)), NAMES)", "ValueError"),
    ("agrl.robustness(F, 'abc', NAMES)", "TypeError ValueError"),
    ("agrl.robustness(F, OK, ['dist_red'])", "ValueError"),
    ("agrl.robustness(F, OK, 3)", "TypeError"),
    ("agrl.satisfied(F, np.full((3, 3), np.nan), NAMES)", "ValueError"),
    ("agrl.run(agrl.Automaton(F), np.full((3, 3), np.nan), NAMES)", "ValueError"),
    ("agrl.run(agrl.Automaton(F), np.zeros((3, 1)), NAMES)", "ValueError"),
    ("agrl.parse(None)", "TypeError"),
    ("agrl.parse('F a', {'a': None})", "TypeError"),
    ("agrl.parse('F (a &')", "FormulaError"),
    ("agrl.parse('x' * 100000 + ' &')", "FormulaError"),
    ("agrl.Automaton(F).step(99, [True, False, False])", "ValueError IndexError"),
    ("agrl.Automaton(F).step(0, [True])", "ValueError"),
    ("agrl.Automaton(F).step('x', [True])", "TypeError"),
    ("agrl.Automaton(3)", "TypeError"),
    ("agrl.load_demos(5)", "TypeError"),
    ("agrl.make(TASK1, rho_max=float('nan'))", "ValueError"),
    ("agrl.make(TASK1, rho_max=-1)", "ValueError"),
    ("agrl.make(TASK1, rho_max=float('inf'))", "ValueError"),
    ("agrl.make(TASK1, gamma=2)", "ValueError"),
    ("agrl.make(TASK1, success_bonus=float('inf'))", "ValueError"),
    ("agrl.make(TASK1, env='point').step([0, 0, 0])", "UsageError RuntimeError"),
    ("e = agrl.make(TASK1, env='point'); e.reset(seed=1); e.step([float('nan')] * 3)",
     "UsageError"),
    ("e = agrl.make(TASK1, env='point'); e.reset(seed=1); e.step([float('inf')] * 3)",
     "UsageError"),
    ("e = agrl.make(TASK1, env='point'); e.reset(seed=1); e.step([0, 0])", "ValueError"),
    ("e = agrl.make(TASK1, env='point'); e.reset(seed=1); e.step('abc')", "TypeError ValueError"),
    ("agrl.make('/dev/zero')", "Error OSError ValueError"),
    ("agrl.make('/nonexistent/task.yaml')", "FileError"),
    ("agrl.load_demos('/dev/zero')", "Error OSError ValueError"),
    ("agrl.load_demos('/nonexistent.h5')", "FileError"),
    ("agrl.Policy('/nonexistent')", "FileError"),
    ("agrl.VectorEnv(TASK1, 0, env='point')", "Error ValueError"),
    ("agrl.VectorEnv(TASK1, 1000000000, env='point')", "Error ValueError"),
    ("v = agrl.VectorEnv(TASK1, 2, env='point'); v.reset(seed=1); v.step(np.full((2, 3), np.nan))",
     "UsageError"),
    ("v = agrl.VectorEnv(TASK1, 2, env='point'); v.reset(seed=1); v.step(np.zeros((3, 3)))",
     "ValueError"),
]

PROGRAM = """
try:
    {call}
except BaseException as e:  # noqa: B036 - reporting which one it was
    names = [c.__name__ for c in type(e).__mro__]
    print("RAISED", " ".join(names))
    print("MESSAGE", str(e)[:400].replace("\\n", " "))
    sys.exit(0)
print("RETURNED")
"""


class Hostile(unittest.TestCase):
    def test_every_bad_call_raises_a_python_exception(self):
        env = dict(os.environ)
        for call, expected in CASES:
            with self.subTest(call=call):
                r = subprocess.run([sys.executable, "-c", PRELUDE + PROGRAM.format(call=call)],
                                   capture_output=True, text=True, env=env, timeout=300)
                self.assertEqual(r.returncode, 0,
                                 f"{call}: the interpreter ended with {r.returncode}\n{r.stderr}")
                lines = r.stdout.splitlines()
                self.assertTrue(lines and lines[0].startswith("RAISED"),
                                f"{call}: no exception\n{r.stdout}")
                raised = lines[0].split()[1:]
                self.assertTrue(any(x in raised for x in expected.split()),
                                f"{call}: raised {raised}, expected one of {expected}\n{r.stdout}")
                self.assertNotIn("internal check failed", r.stdout + r.stderr)
                # agrl's own words, not pybind11's signatures or internal names.
                self.assertNotIn("incompatible function arguments", r.stdout)
                self.assertNotIn("agrl._agrl", r.stdout)

    def test_a_file_that_cannot_be_opened_is_an_os_error_with_its_errno(self):
        import errno
        import tempfile
        import agrl
        with tempfile.TemporaryDirectory() as d:
            loop = os.path.join(d, "loop.yaml")
            os.symlink(loop, loop)
            for call, code in [(lambda: agrl.make(os.path.join(d, "none.yaml")), errno.ENOENT),
                               (lambda: agrl.make(loop), errno.ELOOP),
                               (lambda: agrl.load_demos(d), errno.EISDIR),
                               (lambda: agrl.Policy(os.path.join(d, "none")), errno.ENOENT)]:
                with self.assertRaises(OSError) as c:
                    call()
                self.assertIsInstance(c.exception, agrl.Error)
                self.assertEqual(c.exception.errno, code, str(c.exception))
                self.assertIn(d, str(c.exception))  # agrl's message, naming the file


if __name__ == "__main__":
    unittest.main()
