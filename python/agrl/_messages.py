"""Argument errors in agrl's own words.

pybind11 answers a call with arguments of the wrong type with a TypeError
that lists C++ signatures and names the extension's internal types
("incompatible function arguments ... agrl._agrl.Automaton ...").
``plain_type_errors`` wraps the C++ core's callables so that such a call
raises a TypeError that names the argument, what it must be and what it
was, e.g. ``robustness(): feature_names must be a list of str, got int``.
"""

import functools
import re

_SIGNATURE = re.compile(r"^\s*1\. \((?P<params>.*)\) -> ", re.MULTILINE)

# pybind11's spelling of a parameter type, in words, and a test of a value.
_KINDS = {
    "str": ("a str", lambda v: isinstance(v, str)),
    "int": ("an int", lambda v: isinstance(v, int) and not isinstance(v, bool)),
    "float": ("a number", lambda v: isinstance(v, (int, float)) and not isinstance(v, bool)),
    "bool": ("True or False", lambda v: isinstance(v, bool)),
    "List[str]": ("a list of str",
                  lambda v: isinstance(v, (list, tuple)) and all(isinstance(x, str) for x in v)),
    "List[int]": ("a list of int",
                  lambda v: isinstance(v, (list, tuple)) and all(isinstance(x, int) for x in v)),
    "dict": ("a dict", lambda v: isinstance(v, dict)),
}


def _params(message):
    """[(name, type)] of the first signature in pybind11's message."""
    m = _SIGNATURE.search(message)
    if not m:
        return []
    out, depth, cur = [], 0, ""
    for ch in m.group("params") + ",":
        if ch in "[(":
            depth += 1
        elif ch in "])":
            depth -= 1
        if ch == "," and depth == 0:
            name, _, kind = cur.strip().partition(":")
            out.append((name.strip(), kind.split("=")[0].strip()))
            cur = ""
        else:
            cur += ch
    return out


def _type_name(value):
    return type(value).__name__


def _explain(name, message, args, kwargs):
    """A TypeError in plain words for the call that pybind11 refused."""
    params = _params(message)
    if params and params[0][0] == "self":
        params = params[1:]
        args = args[1:]
    given = dict(zip((p for p, _ in params), args))
    given.update(kwargs)
    for pname, kind in params:
        if pname not in given:
            continue
        value = given[pname]
        if kind.startswith("agrl._agrl."):
            cls = kind.rsplit(".", 1)[1]
            if _type_name(value) != cls:
                return f"{name}(): {pname} must be an agrl.{cls}, got {_type_name(value)}"
            continue
        if kind in _KINDS:
            words, ok = _KINDS[kind]
            if not ok(value):
                return f"{name}(): {pname} must be {words}, got {_type_name(value)}"
    unknown = [k for k in kwargs if k not in {p for p, _ in params}]
    if unknown:
        return f"{name}(): unexpected argument {unknown[0]!r}"
    if len(args) > len(params):
        return f"{name}(): takes {len(params)} arguments, got {len(args)}"
    missing = [p for p, _ in params if p not in given]
    if missing:
        return f"{name}(): missing argument {missing[0]!r}"
    return f"{name}(): an argument has the wrong type"


def _wrap(name, fn):
    @functools.wraps(fn)
    def call(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except TypeError as e:
            if "incompatible function arguments" not in str(e):
                raise
            raise TypeError(_explain(name, str(e), args, kwargs)) from None

    return call


def plain_type_errors(module, functions, classes):
    """Wraps `functions` of `module` and the public methods of `classes`."""
    for f in functions:
        setattr(module, f, _wrap(f, getattr(module, f)))
    for cls in classes:
        for attr, value in list(vars(cls).items()):
            if attr.startswith("__") and attr != "__init__":
                continue
            if callable(value) and not isinstance(value, type):
                setattr(cls, attr, _wrap(f"{cls.__name__.lstrip('_')}.{attr}"
                                         if attr != "__init__" else cls.__name__.lstrip("_"),
                                         value))
