"""agrl: automata-guided reinforcement learning, from Python.

The task language (parse, Automaton, robustness, run), agrl's worlds with
Gymnasium's API (make, VectorEnv), the product MDP around a user's own
environment (ProductWrapper), demonstrations (load_demos) and trained
policies (Policy). The work is done in C++ (agrl._agrl).
"""

import os as _os

from . import _agrl, _paths

# The package and its extension must be the same build: a stale _agrl from
# another version would misread this package's calls.
if _agrl.__version__ != _paths.VERSION:
    raise ImportError(
        f"agrl {_paths.VERSION}'s Python package found the extension of agrl "
        f"{_agrl.__version__} ({_agrl.__file__}): rebuild or reinstall agrl so that the two match")

# agrl's data directory (robots, scenes, tasks), beside this package as it
# was built or installed, unless AGRL_DATA_DIR names another.
if not _os.environ.get("AGRL_DATA_DIR"):
    _agrl._set_data_dir(_os.path.normpath(
        _os.path.join(_os.path.dirname(_os.path.abspath(__file__)), _paths.DATA_DIR_RELATIVE)))
else:
    _agrl._set_data_dir(_os.environ["AGRL_DATA_DIR"])

# A call with arguments of the wrong type says which one, in agrl's words
# (not pybind11's list of C++ signatures).
from . import _messages

_messages.plain_type_errors(
    _agrl, ["parse", "robustness", "run", "satisfied", "load_demos"],
    [_agrl.Automaton, _agrl._Env, _agrl._Policy, _agrl._Product, _agrl._VectorEnv])

from ._agrl import (Automaton, Error, FileError, Formula, FormulaError, UsageError,  # noqa: E402
                    data_dir, load_demos, parse, robustness, run, satisfied)
from .env import Env, Policy, VectorEnv, make, task_path
from .spaces import Box
from .wrappers import ProductWrapper, to_gymnasium

__version__ = _paths.VERSION

__all__ = [
    "Automaton", "Box", "Env", "Error", "FileError", "Formula", "FormulaError", "Policy", "ProductWrapper",
    "UsageError", "VectorEnv", "data_dir", "load_demos", "make", "parse", "robustness", "run",
    "satisfied", "task_path", "to_gymnasium",
]
