"""A JSON Schema (draft 2020-12) subset compiled to one Python predicate: the fast yes/no check of a tree.

Importing jsonschema costs about 0.1 s, half the budget of a CLI call, for a check that passes on every scene
a reader produces. `compile_schema` turns a schema into nested closures that answer "valid or not" with no
import; only a tree they reject goes to jsonschema, which explains the error. The keywords it knows are the
ones canonical.schema.json uses; a schema with any other keyword raises `Unsupported`, and the caller keeps
jsonschema alone. tests/engine/test_schema_check.py checks the predicate against jsonschema on valid and
broken trees.
"""
from __future__ import annotations

from typing import Any, Callable

Check = Callable[[Any], bool]
TypeTest = Callable[[Any], bool]

#: Keywords that carry no constraint.
_ANNOTATIONS = {"$schema", "$id", "title", "description", "$comment", "$defs", "definitions", "examples", "default"}


class Unsupported(ValueError):
    """The schema uses a keyword this compiler does not implement."""


def _equal(a: Any, b: Any) -> bool:
    """JSON equality for const and enum: 1 == 1.0, but True is not 1."""
    if isinstance(a, bool) or isinstance(b, bool):
        return type(a) is type(b) and a == b
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_equal(x, y) for x, y in zip(a, b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_equal(a[k], b[k]) for k in a)
    try:
        return bool(a == b)
    except Exception:  # an ndarray compared with a scalar
        return False


def compile_schema(schema: dict, types: dict[str, TypeTest]) -> Check:
    """The predicate of `schema`; `types` maps each type name it uses (JSON's and any extra ones, such as
    `ndarray`) to an instance test. Local `$ref`s (`#/$defs/...`) are resolved lazily, so recursion works."""
    cache: dict[str, Check] = {}

    def ref(pointer: str) -> Check:
        if not pointer.startswith("#/"):
            raise Unsupported(f"non-local $ref {pointer!r}")
        if pointer not in cache:
            node: Any = schema
            for part in pointer[2:].split("/"):
                node = node[part.replace("~1", "/").replace("~0", "~")]
            cache[pointer] = lambda v: False  # placeholder while compiling a recursive definition
            target = build(node)
            cache[pointer] = target
        slot = pointer
        return lambda v: cache[slot](v)

    def build(node: Any) -> Check:
        if node is True or node == {}:
            return lambda v: True
        if node is False:
            return lambda v: False
        checks: list[Check] = []
        for key, arg in node.items():
            if key in _ANNOTATIONS:
                continue
            checks.append(keyword(key, arg, node))
        checks = [c for c in checks if c is not None]
        if not checks:
            return lambda v: True
        if len(checks) == 1:
            return checks[0]
        return lambda v: all(c(v) for c in checks)

    def type_test(names: str | list[str]) -> TypeTest:
        names = [names] if isinstance(names, str) else list(names)
        try:
            tests = [types[n] for n in names]
        except KeyError as e:
            raise Unsupported(f"type {e.args[0]!r} has no test") from None
        return tests[0] if len(tests) == 1 else (lambda v: any(t(v) for t in tests))

    is_object, is_array, is_string, is_number = (types.get(n, lambda v: False)
                                                  for n in ("object", "array", "string", "number"))

    def keyword(key: str, arg: Any, node: dict) -> Check | None:
        if key == "type":
            return type_test(arg)
        if key == "$ref":
            return ref(arg)
        if key == "const":
            return lambda v: _equal(v, arg)
        if key == "enum":
            return lambda v: any(_equal(v, a) for a in arg)
        if key == "anyOf":
            subs = [build(s) for s in arg]
            return lambda v: any(s(v) for s in subs)
        if key == "allOf":
            subs = [build(s) for s in arg]
            return lambda v: all(s(v) for s in subs)
        if key == "required":
            names = tuple(arg)
            return lambda v: not is_object(v) or all(n in v for n in names)
        if key == "properties":
            props = {k: build(s) for k, s in arg.items()}
            return lambda v: not is_object(v) or all(props[k](x) for k, x in v.items() if k in props)
        if key == "additionalProperties":
            if "patternProperties" in node:
                raise Unsupported("additionalProperties with patternProperties")
            known = set(node.get("properties", ()))
            sub = build(arg)
            return lambda v: not is_object(v) or all(sub(x) for k, x in v.items() if k not in known)
        if key == "items":
            if "prefixItems" in node:
                raise Unsupported("items with prefixItems")
            sub = build(arg)
            return lambda v: not is_array(v) or all(sub(x) for x in v)
        if key == "minItems":
            return lambda v: not is_array(v) or len(v) >= arg
        if key == "maxItems":
            return lambda v: not is_array(v) or len(v) <= arg
        if key == "minLength":
            return lambda v: not is_string(v) or len(v) >= arg
        if key == "maxLength":
            return lambda v: not is_string(v) or len(v) <= arg
        if key == "minimum":
            return lambda v: not is_number(v) or v >= arg
        if key == "maximum":
            return lambda v: not is_number(v) or v <= arg
        if key == "exclusiveMinimum":
            return lambda v: not is_number(v) or v > arg
        if key == "exclusiveMaximum":
            return lambda v: not is_number(v) or v < arg
        raise Unsupported(f"keyword {key!r}")

    return build(schema)
