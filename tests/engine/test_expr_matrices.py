"""Declarative values: rule expressions compose vectors and matrices, and `expr.solve` derives the export direction
of a product of invertible factors."""
from __future__ import annotations

import numpy as np
import pytest

from transpiler.engine import expr
from transpiler.errors import RuleError


def test_matrix_functions_and_defaults():
    m = expr.evaluate("translate(t.position or 0) @ scale(t.scale or 1)", {"t": {"scale": [1, 2, 3]}})
    assert np.allclose(m, np.diag([1, 2, 3, 1]))
    assert expr.evaluate("t.missing or [0, 0, 0]", {"t": {}}) == [0, 0, 0]
    assert np.allclose(expr.evaluate("a - b", {"a": [1, 2, 3], "b": [1, 1, 1]}), [0, 1, 2])
    f = expr.evaluate("frame([0, 0, -1], [0, 1, 0])", {})
    assert np.allclose(f[:3, :3], [[-1, 0, 0], [0, 1, 0], [0, 0, -1]])  # columns: cross(up, d), up, d
    r = expr.evaluate("euler([0, 90, 0], 'yxz')", {})
    assert np.allclose(r[:3, :3] @ [0, 0, 1], [1, 0, 0])
    assert expr.evaluate("suffix(f) == '.wo3'", {"f": "models/A.WO3"})


def test_solve_a_product_for_its_native_factor():
    text = "(matrix(x) if is_list(x) else translate(x.p or 0)) @ matrix([0.5, 0, 0, 0, 0, 0, 1, 0, 0, -0.5, 0, 0, 0, 0, 0, 1])"
    to_world = expr.evaluate("translate([1, 2, 3]) @ euler([10, 20, 30], 'yxz') @ scale([2, 3, 4])", {})
    native = expr.solve(text, "x", to_world, {})
    assert np.allclose(expr.evaluate(text, {"x": native.reshape(-1).tolist()}), to_world)


def test_solve_refuses_what_it_cannot_invert():
    with pytest.raises(RuleError):
        expr.solve("x @ x", "x", np.eye(4), {})
    with pytest.raises(RuleError):
        expr.solve("translate(x) @ scale(2)", "x", np.eye(4), {})  # x is not read as a matrix


def test_diffuse_fresnel_and_rgb():
    from transpiler.converters.common import plastic_fit

    assert expr.evaluate("diffuse_fresnel(1.5)", {}) == pytest.approx(1 - plastic_fit.interface(1.5)[1], abs=1e-5)
    assert expr.evaluate("rgb(c)", {"c": {"rgb": [0.1, 0.2, 0.3]}}) == [0.1, 0.2, 0.3]
    assert expr.evaluate("rgb(c) is missing", {"c": {"texture": "t"}})


def _rule_expressions() -> set[str]:
    """Every expression the bundled rule tables hold (`when`, `export_when`, `expr`, `export_expr`, fixed `expr`)."""
    import yaml

    from transpiler.resources import rules_dir

    found: set[str] = set()

    def walk(v) -> None:
        if isinstance(v, dict):
            for k, x in v.items():
                if k in ("when", "export_when", "expr", "export_expr") and isinstance(x, str):
                    found.add(x)
                else:
                    walk(x)
        elif isinstance(v, list):
            for x in v:
                walk(x)

    for path in sorted(rules_dir().glob("*.yaml")):
        walk(yaml.safe_load(path.read_text(encoding="utf-8")))
    return found


def _outcome(f):
    try:
        v = f()
    except Exception as exc:  # noqa: BLE001 - the kind of failure is part of the outcome
        return ("raises", type(exc).__name__)
    return ("value", np.asarray(v).tolist() if isinstance(v, np.ndarray) else v)


def test_the_compiled_closures_evaluate_every_rule_expression_as_the_tree_walker():
    """expr.evaluate runs each expression as a closure built once; on every expression of the rule tables and
    names set to numbers, colours, textures, strings or nothing, it gives what walking the syntax tree gives."""
    exprs = _rule_expressions()
    assert len(exprs) > 50
    samples = [{}, {"__any": 0.0}, {"__any": 0.5}, {"__any": 1.0}, {"__any": -2.0},
               {"__any": {"rgb": [0.2, 0.5, 0.9]}}, {"__any": {"texture": "t"}}, {"__any": "ggx"},
               {"__any": [1.0, 2.0, 3.0]}, {"__any": np.eye(4)}]
    compared = 0
    for text in sorted(exprs):
        names_used = expr.names_in(text)
        for sample in samples:
            names = {n: sample["__any"] for n in names_used} if sample else {}
            closure = _outcome(lambda: expr.evaluate(text, names))
            walked = _outcome(lambda: expr._eval(expr.compile_expr(text).body, names))
            assert repr(closure) == repr(walked), (text, names)
            compared += 1
    assert compared == len(exprs) * len(samples)
