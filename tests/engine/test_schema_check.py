"""The compiled schema check (transpiler/schema_check.py) agrees with jsonschema on valid and broken trees."""
import copy
import json
import random
from pathlib import Path

import jsonschema
import numpy as np
import pytest

import transpiler
from transpiler import canonical
from transpiler.errors import ConversionError
from transpiler.schema_check import Unsupported, compile_schema

SCENES = Path(__file__).resolve().parents[2] / "scenes"
SAMPLES = [SCENES / "cornell-box.pbrt", SCENES / "cornell-box.xml", SCENES / "probe" / "probe-v4.pbrt",
           SCENES / "probe" / "probe.scn"]

#: Values a broken tree may hold where another was: every JSON kind, the canonical value forms, wrong shapes.
STAND_INS = [None, "", "x", 0, 1, 1.5, -2.0, True, False, [], [1, 2], [1, "a", True], [[1], [2]], [{"a": 1}],
             {}, {"rgb": [1, 2, 3]}, {"rgb": [1, 2]}, {"rgb": [1, 2, 3, 4]}, {"rgb": ["a", 1, 2]},
             {"blackbody": 6500}, {"blackbody": 0}, {"blackbody": -1}, {"blackbody": 6500, "scale": 2},
             {"blackbody": 6500, "scale": "x"}, {"spectrum": [400, 1]}, {"spectrum": np.ones(4)},
             {"spectrum": "a"}, {"named": "gold"}, {"texture": "t"}, {"texture": 1}, {"file": "a.ply"},
             {"file": "a.ply", "kind": "ply"}, {"file": "a.ply", "extra": 1}, {"ref": "r"}, {"medium": "m"},
             np.zeros((2, 3)), np.bool_(True), np.float32(2.0), np.int64(3), (1, 2)]


def _trees():
    return [transpiler.load(p).tree for p in SAMPLES]


def _jsonschema_valid(tree) -> bool:
    return canonical._validator().is_valid(tree)


def _paths(node, prefix=()):
    """Every path into the tree (dict keys and list indices), ndarrays as leaves."""
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, prefix + (i,))


def _set(tree, path, value):
    node = tree
    for p in path[:-1]:
        node = node[p]
    node[path[-1]] = value


def test_the_canonical_schema_compiles():
    assert canonical._fast_check() is not None


@pytest.mark.parametrize("tree", _trees(), ids=[p.name for p in SAMPLES])
def test_sample_trees_are_valid_to_both(tree):
    assert canonical._fast_check()(tree) is True
    assert _jsonschema_valid(tree)


def test_broken_trees_get_the_same_verdict():
    check = canonical._fast_check()
    rng = random.Random(3)
    verdicts = {True: 0, False: 0}
    for tree in _trees():
        paths = [p for p in _paths(tree) if p]
        for _ in range(600):
            broken = copy.deepcopy(tree)
            for _ in range(rng.choice((1, 1, 2))):
                path = rng.choice(paths)
                try:
                    _set(broken, path, copy.deepcopy(rng.choice(STAND_INS)))
                except (KeyError, IndexError, TypeError):
                    continue
            try:
                want = _jsonschema_valid(broken)
            except ValueError:  # jsonschema itself compares an ndarray put where a const or enum is checked
                continue
            assert check(broken) is want, f"verdicts differ after changing {path}"
            verdicts[want] += 1
    assert verdicts[True] > 100 and verdicts[False] > 100  # both verdicts were exercised


@pytest.mark.parametrize("change", [
    lambda t: t.update(version=2), lambda t: t.update(extra=1), lambda t: t.pop("shapes"),
    lambda t: t["shapes"][0].update({"class": "light"}), lambda t: t["shapes"][0].update(type=""),
    lambda t: t["shapes"][0].update(flip_normals=1), lambda t: t["shapes"][0].pop("params"),
    lambda t: t["shapes"][0]["params"].update(x={"blackbody": 0}), lambda t: t.update(objects=[1]),
    lambda t: t["materials"].update(m={"class": "nothing", "type": "x", "params": {}}),
])
def test_each_constraint_of_the_schema_is_enforced(change):
    tree = transpiler.load(SCENES / "cornell-box.pbrt").tree
    assert canonical._fast_check()(tree)
    change(tree)
    assert not _jsonschema_valid(tree)
    assert canonical._fast_check()(tree) is False


def test_keywords_it_lacks_are_refused_not_ignored():
    with pytest.raises(Unsupported):
        compile_schema({"type": "object", "patternProperties": {"^a": {}}}, {"object": lambda v: True})
    with pytest.raises(Unsupported):
        compile_schema({"$ref": "other.json#/a"}, {})


def test_a_recursive_definition():
    schema = {"$defs": {"node": {"type": "object", "properties": {"kids": {"type": "array",
                                                                           "items": {"$ref": "#/$defs/node"}}}}},
              "$ref": "#/$defs/node"}
    check = compile_schema(schema, {"object": lambda v: isinstance(v, dict), "array": lambda v: isinstance(v, list)})
    ok = {"kids": [{"kids": []}, {}]}
    bad = {"kids": [{"kids": [1]}]}
    assert check(ok) and not check(bad)
    assert jsonschema.Draft202012Validator(schema).is_valid(ok)
    assert not jsonschema.Draft202012Validator(schema).is_valid(bad)


def test_an_invalid_tree_still_gets_jsonschemas_message():
    scene = transpiler.load(SCENES / "cornell-box.pbrt")
    scene.tree["shapes"][0]["params"]["x"] = {"rgb": [1, 2]}
    with pytest.raises(ConversionError, match=r"parameter 'x': invalid value before export"):
        canonical.validate(scene.tree, "before export")
