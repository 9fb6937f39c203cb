"""The Python functions' keyword defaults are the library's.

roughride's public functions (roughride.simulate, impact, …) spell out their
keywords for help() and type checkers, and the stubs (__init__.pyi) again;
the values behind them are the library's option structs, which the
bindings (roughride._core) read. This test holds the three to the same
values, so that a default changed in the library cannot leave the Python
side behind.
"""
import ast
import inspect
import os
import re

import pytest

import roughride
from roughride import _core

WRAPPED = ["simulate", "rig", "spectral", "frf", "impact", "infer_road", "merge_roads"]


def core_defaults(name):
    """{keyword: default as Python} from the binding's signature line."""
    first = getattr(_core, name).__doc__.splitlines()[0]
    out = {}
    for m in re.finditer(r"(\w+): [^=,()]+(?:\[[^\]]*\])? = ([^,()]+(?:\([^)]*\))?)", first):
        text = m.group(2).strip()
        try:
            out[m.group(1)] = ast.literal_eval(text)
        except (ValueError, SyntaxError):
            out[m.group(1)] = text  # None, an object repr: compared as text
    return out


def same(a, b):
    # None in a Python signature stands for "not given", which the binding
    # spells as its empty value.
    if a is None or b is None:
        return a == b or (a if b is None else b) in ("", "None", [], ())
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return list(a) == list(b)
    if isinstance(a, str) and not isinstance(b, str):
        return a == repr(b)
    if isinstance(b, str) and not isinstance(a, str):
        return b == repr(a)
    return a == b and type(a) in (type(b), int, float) and type(b) in (type(a), int, float)


def stub_defaults(name):
    path = os.path.join(os.path.dirname(roughride.__file__), "__init__.pyi")
    tree = ast.parse(open(path).read())
    for node in tree.body:
        if isinstance(node, ast.FunctionDef) and node.name == name:
            args = node.args
            out = {}
            for a, d in zip(args.args[len(args.args) - len(args.defaults):], args.defaults):
                out[a.arg] = d
            for a, d in zip(args.kwonlyargs, args.kw_defaults):
                if d is not None:
                    out[a.arg] = d
            # `= ...` in a stub gives no value; the others are literals.
            return {k: ... if isinstance(v, ast.Constant) and v.value is ... else ast.literal_eval(v)
                    for k, v in out.items()}
    return {}


@pytest.mark.parametrize("name", WRAPPED)
def test_a_functions_defaults_are_its_bindings(name):
    core = core_defaults(name)
    wrapper = {k: p.default for k, p in inspect.signature(getattr(roughride, name)).parameters.items()
               if p.default is not inspect.Parameter.empty}
    assert wrapper, name
    compared = 0
    for key, value in wrapper.items():
        if key in core:
            compared += 1
            assert same(value, core[key]), f"{name}({key}=…): roughride says {value!r}, the library {core[key]!r}"
    assert compared >= 1, name


@pytest.mark.parametrize("name", WRAPPED)
def test_the_stubs_defaults_are_the_functions(name):
    stub = stub_defaults(name)
    wrapper = {k: p.default for k, p in inspect.signature(getattr(roughride, name)).parameters.items()
               if p.default is not inspect.Parameter.empty}
    for key, value in stub.items():
        if value is ...:
            continue
        assert key in wrapper, f"{name}: the stub has {key}, the function not"
        assert same(value, wrapper[key]), f"{name}({key}=…): the stub says {value!r}, the function {wrapper[key]!r}"


def test_the_check_can_fail():
    # A default that differs is found: the comparison is not vacuous.
    assert not same(100.0, 1000.0) and not same("8h", "4h") and not same(0.05, 0.5)
    assert same((), []) and same(None, "") and same(1, 1.0)
