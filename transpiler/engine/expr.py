"""A tiny, safe expression language for rule conditions (`when`, `export_when`,
`fixed.expr`) and values (a parameter's `expr`): names (`a.b` reads key b of an
object value a), literals, arithmetic (element-wise on vectors), comparisons,
and/or/not (`x or d`: x when set, else d), `@` (matrix product), and named
functions: predicates, and the vectors and 4x4 matrices of `_MATRIX_FUNCS`
(column-vector convention, p' = M @ p). Rule tables are data; this keeps them
free of Python.

A parameter's `expr` gives the canonical value from native names on import;
`solve` derives the export direction when the expression is a product of
invertible factors of which one names the native parameter, so a fixed frame
change (`transform @ scale(2)`) needs no converter pair."""
from __future__ import annotations

import ast
import math
import operator
from functools import lru_cache
from typing import Any, Callable, Mapping

import numpy as np

from .. import transforms
from ..converters.common.spectrum import picks_named
from ..errors import ConversionError, RuleError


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
    """A coloured RGB eta/k that is a named conductor's RGB (common.spectrum.picks_named; Mitsuba's `material` presets)."""
    return picks_named(eta, k)


def _vec(v: Any, n: int = 3) -> np.ndarray:
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    if a.size == 1:
        a = np.repeat(a, n)
    if a.size != n:
        raise ValueError(f"expected {n} numbers, got {a.size}")
    return a


def _matrix(v: Any) -> np.ndarray:
    """A 4x4 from 16 numbers in rows (or a 4x4 array as it is)."""
    return np.asarray(v, dtype=np.float64).reshape(4, 4).copy()


def _translate(v: Any) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = _vec(v)
    return m


def _scale(v: Any) -> np.ndarray:
    return np.diag([*_vec(v), 1.0])


def _axis_rotation(axis: str, deg: float) -> np.ndarray:
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    i, j = {"x": (1, 2), "y": (2, 0), "z": (0, 1)}[axis]
    m = np.eye(4)
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


def _euler(deg: Any, order: str) -> np.ndarray:
    """Rotations by angles (degrees, given as x, y, z) about the axes in `order`, the first leftmost:
    euler(r, "yxz") = Ry(r.y) @ Rx(r.x) @ Rz(r.z)."""
    r = dict(zip("xyz", _vec(deg)))
    m = np.eye(4)
    for axis in order:
        m = m @ _axis_rotation(axis, r[axis])
    return m


def _frame(direction: Any, up: Any) -> np.ndarray:
    """The rotation whose columns are (normalize(cross(up, d)), the up orthogonalised, d normalized): local +z
    along `direction`, +y towards `up` (the frame of transforms.look_at_to_world)."""
    d = _vec(direction)
    d = d / np.linalg.norm(d)
    x = np.cross(_vec(up), d)
    x = x / np.linalg.norm(x)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2] = x, np.cross(d, x), d
    return m


def _column(m: Any, i: int) -> list:
    return [float(x) for x in np.asarray(m, dtype=np.float64).reshape(4, 4)[:3, int(i)]]


def _is_list(v: Any) -> bool:
    return isinstance(v, (list, tuple, np.ndarray))


def _rgb(v: Any) -> Any:
    """A colour as a list of three numbers (an {"rgb"} value or a number); anything else as missing."""
    if isinstance(v, dict) and "rgb" in v:
        return [float(x) for x in v["rgb"]]
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return [float(v)] * 3
    return MISSING


def _diffuse_fresnel(eta: float) -> float:
    """The internal diffuse Fresnel reflectance of a smooth dielectric interface of relative IOR `eta`:
    2 int_0^1 F(mu) mu dmu for light inside the denser side, total internal reflection included (the F_int of a
    layered plastic, docs/canonical.md section 6)."""
    eta = float(eta)
    if eta == 1.0:
        return 0.0
    mu = (np.arange(4096) + 0.5) / 4096  # the cosine inside
    sin_t2 = eta * eta * (1.0 - mu * mu)
    cos_t = np.sqrt(np.clip(1.0 - sin_t2, 0.0, 1.0))
    rs = (eta * mu - cos_t) / (eta * mu + cos_t)
    rp = (mu - eta * cos_t) / (mu + eta * cos_t)
    f = np.where(sin_t2 >= 1.0, 1.0, 0.5 * (rs * rs + rp * rp))
    return float(2.0 * np.mean(f * mu))


_MATRIX_FUNCS = {
    "matrix": _matrix,
    "translate": _translate,
    "scale": _scale,
    "euler": _euler,
    "frame": _frame,
    "inverse": lambda m: np.linalg.inv(_matrix(m)),
    "det": lambda m: transforms.det(_matrix(m)[:3, :3]),
    "column": _column,
    "is_list": _is_list,
    "item": lambda v, i: v[int(i)] if _is_list(v) else v,  # a number stands for every item (a square size)
    "suffix": lambda path: ("." + str(path).rsplit(".", 1)[-1].lower()) if "." in str(path) else "",
    "mean": lambda v: float(np.mean(np.asarray(v, dtype=np.float64))),
    "rgb": _rgb,
    "diffuse_fresnel": _diffuse_fresnel,
}

FUNCS = {
    **_MATRIX_FUNCS,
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
    ast.Name, ast.Load, ast.Constant, ast.Call, ast.Tuple, ast.List, ast.IfExp, ast.MatMult, ast.Attribute,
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
    return _closure(text)(names)


@lru_cache(maxsize=None)
def _closure(text: str) -> Callable[[Mapping[str, Any]], Any]:
    """`text` as a Python closure over the names, built once: the same semantics as `_eval`, without dispatching
    on the node type at every evaluation (rules evaluate their `when` for every element of big scenes)."""
    return _build(compile_expr(text).body)


_BIN_OPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
            ast.Pow: operator.pow, ast.MatMult: operator.matmul}
_LAZY_FUNCS = ("is_texture", "named", "near_named")  # called even with a missing argument


def _build(node: ast.AST) -> Callable[[Mapping[str, Any]], Any]:
    """The closure of one node (see `_eval`, which it mirrors case by case)."""
    if isinstance(node, ast.Constant):
        value = node.value
        return lambda names: value
    if isinstance(node, ast.Name):
        ident = node.id
        if ident in ("true", "True"):
            return lambda names: True
        if ident in ("false", "False"):
            return lambda names: False
        if ident in ("none", "None", "missing"):
            return lambda names: MISSING
        if ident.startswith("has_"):
            key = ident[4:]
            return lambda names: key in names
        return lambda names: names.get(ident, MISSING)
    if isinstance(node, ast.Attribute):
        owner_of, attr = _build(node.value), node.attr

        def attribute(names):
            owner = owner_of(names)
            return owner.get(attr, MISSING) if isinstance(owner, Mapping) else MISSING
        return attribute
    if isinstance(node, ast.BoolOp):
        parts = [_build(v) for v in node.values]
        if isinstance(node.op, ast.And):
            return lambda names: all(_truthy(f(names)) for f in parts)

        def either(names):
            last: Any = MISSING
            for f in parts:
                last = f(names)
                if _truthy(last):
                    return last
            return last
        return either
    if isinstance(node, ast.UnaryOp):
        operand = _build(node.operand)
        if isinstance(node.op, ast.Not):
            return lambda names: not _truthy(operand(names))
        return lambda names: -operand(names)
    if isinstance(node, ast.IfExp):
        test, body, orelse = _build(node.test), _build(node.body), _build(node.orelse)
        return lambda names: body(names) if _truthy(test(names)) else orelse(names)
    if isinstance(node, ast.BinOp):
        left, right, op = _build(node.left), _build(node.right), _BIN_OPS[type(node.op)]
        matmul = isinstance(node.op, ast.MatMult)

        def binop(names):
            a, b = left(names), right(names)
            if a is MISSING or b is MISSING:
                return MISSING
            if matmul or _is_list(a) or _is_list(b):
                try:  # vectors element-wise, matrices by product
                    return op(np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64))
                except (TypeError, ValueError):
                    return MISSING
            try:
                return op(_comparable(a), _comparable(b))
            except (TypeError, ZeroDivisionError):
                return MISSING
        return binop
    if isinstance(node, ast.Compare):
        first = _build(node.left)
        chain = [(op, _build(comp)) for op, comp in zip(node.ops, node.comparators)]

        def compare(names):
            left = first(names)
            for op, comp in chain:
                right = comp(names)
                if not _compare(op, left, right):
                    return False
                left = right
            return True
        return compare
    if isinstance(node, (ast.Tuple, ast.List)):
        elts = [_build(e) for e in node.elts]
        return lambda names: [f(names) for f in elts]
    if isinstance(node, ast.Call):
        args_of = [_build(a) for a in node.args]
        func, lazy = FUNCS[node.func.id], node.func.id in _LAZY_FUNCS

        def call(names):
            args = [f(names) for f in args_of]
            if not lazy and any(a is MISSING for a in args):
                return MISSING
            return func(*args)
        return call
    raise RuleError(f"cannot evaluate {ast.dump(node)}")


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
    if isinstance(node, ast.Attribute):
        owner = _eval(node.value, names)
        return owner.get(node.attr, MISSING) if isinstance(owner, Mapping) else MISSING
    if isinstance(node, ast.BoolOp):
        if isinstance(node.op, ast.And):
            return all(_truthy(_eval(v, names)) for v in node.values)
        last: Any = MISSING
        for v in node.values:  # `x or d`: the first value that is set and true (a default for a missing x)
            last = _eval(v, names)
            if _truthy(last):
                return last
        return last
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
               ast.Pow: operator.pow, ast.MatMult: operator.matmul}
        if isinstance(node.op, ast.MatMult) or _is_list(a) or _is_list(b):
            try:  # vectors element-wise, matrices by product
                return ops[type(node.op)](np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64))
            except (TypeError, ValueError):
                return MISSING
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
    if isinstance(v, np.ndarray):
        return True
    return v is not MISSING and bool(v)


def _factors(node: ast.AST) -> list[ast.AST]:
    """The operands of a chain of `@`, left to right."""
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.MatMult):
        return _factors(node.left) + _factors(node.right)
    return [node]


def _names_in(node: ast.AST) -> set[str]:
    return {n.id for n in ast.walk(node) if isinstance(n, ast.Name)}


def names_in(text: str) -> set[str]:
    """The names an expression reads (`has_x` as x)."""
    return {n[4:] if n.startswith("has_") else n for n in _names_in(compile_expr(text))}


def solve(text: str, unknown: str, target: Any, names: Mapping[str, Any]) -> np.ndarray:
    """The matrix the native name `unknown` must hold for `text` (a parameter's import `expr`) to give `target`.

    `text` must be a product A1 @ ... @ X @ B1 @ ... where exactly one factor X names `unknown` and reads it as a
    matrix (`matrix(unknown)`, so a matrix written there reads back as itself) and every other factor is
    evaluated from `names` and must be invertible: X = inv(A1 @ ...) @ target @ inv(B1 @ ...)."""
    factors = _factors(compile_expr(text).body)
    at = [i for i, f in enumerate(factors) if unknown in _names_in(f)]
    if len(at) != 1:
        raise RuleError(f"expression {text!r}: {unknown!r} must be in exactly one factor of a product to solve for it")
    reads = any(isinstance(n, ast.Call) and n.func.id == "matrix" and n.args and isinstance(n.args[0], ast.Name)
                and n.args[0].id == unknown for n in ast.walk(factors[at[0]]))
    if not reads and not (isinstance(factors[at[0]], ast.Name) and factors[at[0]].id == unknown):
        raise RuleError(f"expression {text!r}: the factor naming {unknown!r} does not read it as matrix({unknown})")
    left, right = np.eye(4), np.eye(4)
    for i, f in enumerate(factors):
        if i == at[0]:
            continue
        m = _eval(f, names)
        if m is MISSING:
            raise ConversionError(f"expression {text!r}: a factor cannot be evaluated on export")
        m = _matrix(m)
        if abs(transforms.det(m)) < 1e-300:
            raise ConversionError(f"expression {text!r}: a factor is singular, so {unknown!r} cannot be derived")
        if i < at[0]:
            left = left @ m
        else:
            right = right @ m
    return np.linalg.inv(left) @ _matrix(target) @ np.linalg.inv(right)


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
