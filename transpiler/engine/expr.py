"""A tiny, safe expression language for rule conditions (`when`, `export_when`,
`fixed.expr`): names, literals, arithmetic, comparisons, and/or/not, and a few
named predicates. Rule tables are data; this keeps them free of Python."""
from __future__ import annotations

import ast
import math
import operator
from functools import lru_cache
from typing import Any, Mapping

from ..errors import RuleError


def _is_texture(v: Any) -> bool:
    return isinstance(v, dict) and "texture" in v


def _named(v: Any, prefix: str = "") -> bool:
    return isinstance(v, dict) and "named" in v and str(v["named"]).startswith(prefix)


def _scalar(v: Any) -> Any:
    """Gray value of a constant spectrum (a number or an rgb with equal parts)."""
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return v
    if isinstance(v, dict) and "rgb" in v:
        r = v["rgb"]
        if r[0] == r[1] == r[2]:
            return r[0]
    return None


def _near_named(eta: Any, k: Any) -> bool:
    """A coloured RGB eta/k that is a named conductor's RGB (spectrum.picks_named; Mitsuba's `material` presets)."""
    from ..converters.spectrum import picks_named

    return picks_named(eta, k)


FUNCS = {
    "is_texture": _is_texture,
    "named": _named,
    "near_named": _near_named,
    "gray": _scalar,
    "abs": abs,
    "min": min,
    "max": max,
    "sqrt": math.sqrt,
    "len": len,
}

_ALLOWED = (
    ast.Expression, ast.BoolOp, ast.And, ast.Or, ast.UnaryOp, ast.Not, ast.USub,
    ast.BinOp, ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Pow, ast.Compare, ast.Eq,
    ast.NotEq, ast.Lt, ast.LtE, ast.Gt, ast.GtE, ast.In, ast.NotIn, ast.Is, ast.IsNot,
    ast.Name, ast.Load, ast.Constant, ast.Call, ast.Tuple, ast.List, ast.IfExp,
)


@lru_cache(maxsize=None)
def compile_expr(text: str) -> ast.Expression:
    try:
        tree = ast.parse(text, mode="eval")
    except SyntaxError as exc:
        raise RuleError(f"bad expression {text!r}: {exc.msg}") from None
    for node in ast.walk(tree):
        if not isinstance(node, _ALLOWED):
            raise RuleError(f"expression {text!r} uses {type(node).__name__}, which rules may not use")
        if isinstance(node, ast.Call) and not (isinstance(node.func, ast.Name) and node.func.id in FUNCS):
            raise RuleError(f"expression {text!r} calls an unknown function")
    return tree


class _Missing:
    """Value of a name the element does not have: compares unequal to anything."""

    def __repr__(self) -> str:
        return "missing"


MISSING = _Missing()


def evaluate(text: str, names: Mapping[str, Any]) -> Any:
    """Evaluate `text` with `names` (parameter values); `has_x` is true when x is set."""
    tree = compile_expr(text)
    return _eval(tree.body, names)


def _eval(node: ast.AST, names: Mapping[str, Any]) -> Any:
    if isinstance(node, ast.Constant):
        return node.value
    if isinstance(node, ast.Name):
        if node.id in ("true", "True"):
            return True
        if node.id in ("false", "False"):
            return False
        if node.id in ("none", "None", "missing"):
            return MISSING
        if node.id.startswith("has_"):
            return node.id[4:] in names
        return names.get(node.id, MISSING)
    if isinstance(node, ast.BoolOp):
        if isinstance(node.op, ast.And):
            return all(_truthy(_eval(v, names)) for v in node.values)
        return any(_truthy(_eval(v, names)) for v in node.values)
    if isinstance(node, ast.UnaryOp):
        v = _eval(node.operand, names)
        return (not _truthy(v)) if isinstance(node.op, ast.Not) else -v
    if isinstance(node, ast.IfExp):
        return _eval(node.body, names) if _truthy(_eval(node.test, names)) else _eval(node.orelse, names)
    if isinstance(node, ast.BinOp):
        a, b = _eval(node.left, names), _eval(node.right, names)
        if a is MISSING or b is MISSING:
            return MISSING
        ops = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
               ast.Pow: operator.pow}
        try:
            return ops[type(node.op)](_comparable(a), _comparable(b))
        except (TypeError, ZeroDivisionError):
            return MISSING
    if isinstance(node, ast.Compare):
        left = _eval(node.left, names)
        for op, comp in zip(node.ops, node.comparators):
            right = _eval(comp, names)
            if not _compare(op, left, right):
                return False
            left = right
        return True
    if isinstance(node, (ast.Tuple, ast.List)):
        return [_eval(e, names) for e in node.elts]
    if isinstance(node, ast.Call):
        args = [_eval(a, names) for a in node.args]
        if any(a is MISSING for a in args) and node.func.id not in ("is_texture", "named", "near_named"):
            return MISSING
        return FUNCS[node.func.id](*args)
    raise RuleError(f"cannot evaluate {ast.dump(node)}")


def _truthy(v: Any) -> bool:
    return v is not MISSING and bool(v)


def _compare(op: ast.cmpop, a: Any, b: Any) -> bool:
    if isinstance(op, (ast.Is, ast.IsNot)):
        same = a is b
        return same if isinstance(op, ast.Is) else not same
    if a is MISSING or b is MISSING:
        return isinstance(op, ast.NotEq) and (a is not b)
    a, b = _comparable(a), _comparable(b)
    try:
        if isinstance(op, ast.Eq):
            return a == b
        if isinstance(op, ast.NotEq):
            return a != b
        if isinstance(op, ast.Lt):
            return a < b
        if isinstance(op, ast.LtE):
            return a <= b
        if isinstance(op, ast.Gt):
            return a > b
        if isinstance(op, ast.GtE):
            return a >= b
        if isinstance(op, ast.In):
            return a in b
        if isinstance(op, ast.NotIn):
            return a not in b
    except TypeError:
        return False
    return False


def _comparable(v: Any) -> Any:
    """Let `reflectance == 0.5` hold for a gray rgb, as a rule author means it."""
    g = _scalar(v)
    return g if g is not None else v
