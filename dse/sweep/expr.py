"""A small, safe expression language for sweep constraints and derived values.

Expressions are parsed with :mod:`ast` and *interpreted* node by node; nothing
is compiled or passed to ``eval``.  Only a whitelist of node types is accepted:

- numbers, strings, ``true``/``false`` (and Python's ``True``/``False``);
- dotted names of config keys (``volume.n``, ``vmu.nodes``, ``scene.nx``);
- arithmetic ``+ - * / // % **`` on numbers (``+`` also joins strings);
- comparisons ``== != < <= > >= in not in`` (chains allowed), ``and or not``;
- ``A if COND else B``; lists and tuples (for ``in``);
- calls of: min, max, abs, round, int, float, ceil, floor, sqrt, log, log2, log10.

Attribute access is only ever a dotted name: ``volume.n`` is looked up as the
key ``"volume.n"``, never as an attribute of a Python object, so there is no
way to reach Python internals.  Sizes are bounded (expression length, integer
magnitude, exponents) so an expression cannot hang or exhaust memory.
"""

from __future__ import annotations

import ast
import math
import operator
from typing import Any, Callable, Mapping

__all__ = ["Expr", "ExprError", "MAX_EXPR_CHARS", "FUNCTIONS"]

MAX_EXPR_CHARS = 500
_MAX_INT = 2 ** 128
_MAX_INT_EXPONENT = 256

#: Functions an expression may call.
FUNCTIONS: dict[str, Callable[..., Any]] = {
    "min": min, "max": max, "abs": abs, "round": round, "int": int, "float": float,
    "ceil": math.ceil, "floor": math.floor, "sqrt": math.sqrt, "log": math.log,
    "log2": math.log2, "log10": math.log10,
}
_CONSTANTS = {"true": True, "false": False}

_BINOPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
           ast.Div: operator.truediv, ast.FloorDiv: operator.floordiv, ast.Mod: operator.mod,
           ast.Pow: operator.pow}
_CMPOPS = {ast.Eq: operator.eq, ast.NotEq: operator.ne, ast.Lt: operator.lt,
           ast.LtE: operator.le, ast.Gt: operator.gt, ast.GtE: operator.ge,
           ast.In: lambda a, b: a in b, ast.NotIn: lambda a, b: a not in b}
_ALLOWED = (ast.Expression, ast.BoolOp, ast.And, ast.Or, ast.UnaryOp, ast.Not, ast.USub,
            ast.UAdd, ast.BinOp, ast.Compare, ast.IfExp, ast.Constant, ast.Name, ast.Load,
            ast.Attribute, ast.Call, ast.Tuple, ast.List, *_BINOPS, *_CMPOPS)


class ExprError(ValueError):
    """An expression that cannot be parsed or evaluated; the message is the rule."""


def _dotted(node: ast.AST) -> str | None:
    """``a.b.c`` for a chain of attributes on a name, else None."""
    parts = []
    while isinstance(node, ast.Attribute):
        parts.append(node.attr)
        node = node.value
    if isinstance(node, ast.Name):
        parts.append(node.id)
        return ".".join(reversed(parts))
    return None


def _is_number(v: Any) -> bool:
    """True for an int or float that is not a bool."""
    return isinstance(v, (int, float)) and not isinstance(v, bool)


class Expr:
    """A parsed expression: ``Expr("vmu.nodes <= volume.n").evaluate(values)``.

    ``names`` holds every dotted name it reads (for checking them before any
    point is expanded).  ``evaluate`` takes any mapping from those names to
    values and raises :class:`ExprError` with a readable rule on failure.
    """

    def __init__(self, text: str) -> None:
        """Parse ``text``; :class:`ExprError` when it is empty, too long, not an
        expression, or uses anything outside the whitelist."""
        if not isinstance(text, str) or not text.strip():
            raise ExprError("must be a non-empty expression")
        if len(text) > MAX_EXPR_CHARS:
            raise ExprError(f"is longer than {MAX_EXPR_CHARS} characters")
        self.text = text
        try:
            self._tree = ast.parse(text.strip(), mode="eval")
        except SyntaxError as exc:
            raise ExprError(f"is not a valid expression ({exc.msg}, column "
                            f"{exc.offset or 0})") from None
        names: set[str] = set()
        self._check(self._tree, names)
        self.names = frozenset(names)

    def _check(self, node: ast.AST, names: set[str]) -> None:
        """Walk the tree: refuse a node outside the whitelist, collect the dotted names."""
        if isinstance(node, ast.Attribute):
            name = _dotted(node)
            if name is None:
                raise ExprError("only dotted config keys may use '.', e.g. volume.n")
            names.add(name)
            return
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
                raise ExprError(f"may only call {', '.join(FUNCTIONS)}")
            if node.keywords:
                raise ExprError("function calls take positional arguments only")
            for arg in node.args:
                if isinstance(arg, ast.Starred):
                    raise ExprError("function calls take positional arguments only")
                self._check(arg, names)
            return
        if not isinstance(node, _ALLOWED):
            raise ExprError(f"uses {type(node).__name__}, which sweep expressions do not "
                            "allow (see docs/sweeps.md for what they may contain)")
        if isinstance(node, ast.Constant) and not isinstance(node.value, (int, float, str)):
            raise ExprError(f"uses the constant {node.value!r}, which is not a number, "
                            "string or true/false")
        if isinstance(node, ast.Name):
            if node.id in FUNCTIONS:
                raise ExprError(f"names the function {node.id} without calling it")
            if node.id not in _CONSTANTS and node.id not in ("True", "False"):
                names.add(node.id)
            return
        for child in ast.iter_child_nodes(node):
            self._check(child, names)

    def evaluate(self, values: Mapping[str, Any]) -> Any:
        """The expression's value with every name looked up in ``values``."""
        try:
            return self._eval(self._tree.body, values)
        except ExprError:
            raise
        except (ArithmeticError, TypeError, ValueError) as exc:
            raise ExprError(f"cannot be evaluated: {exc}") from None

    def _eval(self, node: ast.AST, env: Mapping[str, Any]) -> Any:
        """The value of ``node`` with names looked up in ``env`` (the whitelist only:
        :meth:`_check` has refused everything else)."""
        if isinstance(node, ast.Constant):
            return node.value
        if isinstance(node, (ast.Name, ast.Attribute)):
            name = node.id if isinstance(node, ast.Name) else _dotted(node)
            if name in _CONSTANTS:
                return _CONSTANTS[name]
            if name in ("True", "False"):
                return name == "True"
            try:
                return env[name]
            except KeyError:
                raise ExprError(f"refers to {name}, which has no value here") from None
        if isinstance(node, ast.BoolOp):
            is_and = isinstance(node.op, ast.And)
            for sub in node.values:
                v = self._bool(self._eval(sub, env))
                if v != is_and:
                    return v
            return is_and
        if isinstance(node, ast.UnaryOp):
            v = self._eval(node.operand, env)
            if isinstance(node.op, ast.Not):
                return not self._bool(v)
            if not _is_number(v):
                raise ExprError(f"cannot negate {v!r}: not a number")
            return -v if isinstance(node.op, ast.USub) else +v
        if isinstance(node, ast.BinOp):
            return self._binop(node, self._eval(node.left, env), self._eval(node.right, env))
        if isinstance(node, ast.Compare):
            left = self._eval(node.left, env)
            for op, right_node in zip(node.ops, node.comparators):
                right = self._eval(right_node, env)
                if not _CMPOPS[type(op)](left, right):
                    return False
                left = right
            return True
        if isinstance(node, ast.IfExp):
            test = self._bool(self._eval(node.test, env))
            return self._eval(node.body if test else node.orelse, env)
        if isinstance(node, (ast.Tuple, ast.List)):
            return tuple(self._eval(e, env) for e in node.elts)
        if isinstance(node, ast.Call):
            args = [self._eval(a, env) for a in node.args]
            return self._finite(FUNCTIONS[node.func.id](*args))
        raise ExprError(f"uses {type(node).__name__}, which is not allowed")  # unreachable

    @staticmethod
    def _bool(v: Any) -> bool:
        """``v`` when it is a bool; ExprError otherwise (``and``, ``or``, ``not``, ``if``)."""
        if not isinstance(v, bool):
            raise ExprError(f"needs true or false here, got {v!r}")
        return v

    def _binop(self, node: ast.BinOp, a: Any, b: Any) -> Any:
        """``a OP b`` for numbers (``+`` also joins strings), with its size bounded."""
        if isinstance(node.op, ast.Add) and isinstance(a, str) and isinstance(b, str):
            return a + b
        if not (_is_number(a) and _is_number(b)):
            raise ExprError(f"arithmetic needs numbers, got {a!r} and {b!r}")
        if isinstance(node.op, ast.Pow) and isinstance(a, int) and isinstance(b, int) \
                and abs(b) > _MAX_INT_EXPONENT:
            raise ExprError(f"the exponent {b} is too large")
        return self._finite(_BINOPS[type(node.op)](a, b))

    @staticmethod
    def _finite(v: Any) -> Any:
        """``v`` when it is a finite number of bounded size; ExprError otherwise."""
        if isinstance(v, bool):
            return v
        if isinstance(v, int) and abs(v) > _MAX_INT:
            raise ExprError("gives an integer too large for a config value")
        if isinstance(v, float) and not math.isfinite(v):
            raise ExprError(f"gives {v}, not a finite number")
        if isinstance(v, complex):
            raise ExprError("gives a complex number")
        return v

    def __repr__(self) -> str:
        return f"Expr({self.text!r})"
