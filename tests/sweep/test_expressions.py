"""The safe expression language of sweep constraints and derived values."""

from __future__ import annotations

import pytest

from dse.sweep.expr import Expr, ExprError

ENV = {"volume.n": 256, "vmu.nodes": 64, "memory.cycle_ns": 100.0,
       "vmu.interpolation": "continuous", "rdp.culling": True}


@pytest.mark.parametrize("text, expected", [
    ("vmu.nodes <= volume.n", True),
    ("volume.n // vmu.nodes", 4),
    ("memory.cycle_ns / 2 + 1", 51.0),
    ("2 ** 10", 1024),
    ("-volume.n % 7", (-256) % 7),
    ("max(vmu.nodes, 100, volume.n / 4)", 100),
    ("min(1, 2) < log2(volume.n) <= 8", True),
    ("sqrt(volume.n) == 16 and not rdp.culling == false", True),
    ("vmu.interpolation in ['continuous', 'bilinear_literal']", True),
    ("vmu.interpolation not in ('discrete',)", True),
    ("'c' + 'd' == 'cd'", True),
    ("64 if vmu.interpolation == 'continuous' else 32", 64),
    ("ceil(volume.n / 3) + floor(2.7) + round(2.5) + int(3.9) + abs(-1)", 86 + 2 + 2 + 3 + 1),
    ("rdp.culling or 1 / 0 == 1", True),            # short-circuits like Python
    ("True == true", True),
])
def test_expressions_evaluate_like_python_arithmetic(text, expected):
    assert Expr(text).evaluate(ENV) == expected


def test_names_are_the_dotted_keys_read():
    assert Expr("max(vmu.nodes, scene.nx) <= volume.n").names == {
        "vmu.nodes", "scene.nx", "volume.n"}


@pytest.mark.parametrize("text, needle", [
    ("__import__('os').system('true')", "may only call"),
    ("(1).__class__", "only dotted config keys"),
    ("volume.n.__class__.__mro__", None),          # parses as a name; has no value
    ("lambda: 1", "Lambda"),
    ("[x for x in (1, 2)]", "ListComp"),
    ("volume['n']", "Subscript"),
    ("f'{volume.n}'", "JoinedStr"),
    ("min(*[1, 2])", "positional arguments only"),
    ("round(2.5, ndigits=1)", "positional arguments only"),
    ("volume.n = 3", "not a valid expression"),
    ("", "non-empty"),
    ("1 + " * 200 + "1", "longer than"),
    ("max", "without calling it"),
    ("None", "not a number, string or true/false"),
])
def test_anything_outside_the_whitelist_is_refused(text, needle):
    if needle is None:
        with pytest.raises(ExprError, match="has no value"):
            Expr(text).evaluate(ENV)
        return
    with pytest.raises(ExprError, match=needle):
        Expr(text).evaluate(ENV)


@pytest.mark.parametrize("text, needle", [
    ("10 ** 1000", "exponent 1000 is too large"),
    ("10 ** 200", "too large"),
    ("2.0 ** 5000", "cannot be evaluated"),
    ("1 / 0", "cannot be evaluated: division by zero"),
    ("log(0)", "cannot be evaluated"),
    ("float('nan') + 1", "not a finite number"),
    ("(-8) ** 0.5", "complex"),
    ("'a' * 3", "arithmetic needs numbers"),
    ("rdp.culling + 1", "arithmetic needs numbers"),
    ("volume.n and true", "needs true or false"),
    ("missing.key > 1", "refers to missing.key, which has no value"),
    ("'a' < 1", "cannot be evaluated"),
])
def test_evaluation_errors_are_readable_and_bounded(text, needle):
    with pytest.raises(ExprError, match=needle):
        Expr(text).evaluate(ENV)
