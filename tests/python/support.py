"""What the Python tests share: the agrl CLI beside the module (AGRL_BIN,
set by ctest), the source tree's tasks, temporary directories."""

import json
import os
import shutil
import subprocess
import tempfile
import unittest

SOURCE = os.environ.get("AGRL_SOURCE_DIR",
                        os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
AGRL = os.environ.get("AGRL_BIN", os.path.join(SOURCE, "build", "app", "agrl"))
TASK1 = os.path.join(SOURCE, "assets", "tasks", "task1.yaml")
TASK2 = os.path.join(SOURCE, "assets", "tasks", "task2.yaml")


def cli(*args, check=True):
    """Runs the agrl CLI; returns its stdout."""
    r = subprocess.run([AGRL, *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"agrl {' '.join(map(str, args))} exited {r.returncode}:\n{r.stderr}")
    return r.stdout


def cli_json(*args):
    return json.loads(cli(*args))


class TempDirCase(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="agrl_py_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def path(self, name):
        return os.path.join(self.tmp, name)


def read_csv(path):
    """A CSV of agrl's: header, then rows of strings."""
    with open(path) as f:
        lines = f.read().strip().split("\n")
    return lines[0].split(","), [line.split(",") for line in lines[1:]]
