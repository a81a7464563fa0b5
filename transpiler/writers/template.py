"""The generic writer: a format's templates plus the `syntax` table of its rule header.

A format declared with `write: {template: NAME}` (or `write: {files: [{suffix, template}, ...]}` for a scene
split over several files; rules/<id>.yaml) is written by rendering templates/NAME with the exported native tree.
The template lays out the structure (which node goes where); the filters and functions below write every value
as the `syntax` table says: numbers (shortest text that reads back to the same double, never a non-finite one),
booleans, strings and their escaping, arrays, colours, spectra, matrices and their layout, references (by id, or
by a name made safe and unique), file paths, textures inlined as objects, and each parameter of a typed
parameter list (`param`: a pattern per slot type and per value kind, such as `"float {name}" [ {numbers} ]`).
No Python here knows any format; docs/rules.md (section 8) lists the keys, docs/formats.md what a template sees.
"""
from __future__ import annotations

import json
import re
import string as _string
from typing import Any, Iterable, Iterator

import numpy as np

from .. import transforms
from ..errors import ConversionError
from ..native import NativeScene, Node, Param
from .common import _C0, comment_text, environment, num, num_texts, value_kind

_DEFAULTS: dict[str, Any] = {
    "bool": ["false", "true"],
    "string": {"quote": '"', "escape": "json"},
    "number": {"in_arrays": "scalar"},
    "array": {"open": "[", "sep": ", ", "close": "]"},
    "object": {"open": "{", "sep": ", ", "close": "}", "pair": ": ", "type_key": "type"},
    "rgb": "array",
    "spectrum": "refuse",
    "matrix": {"layout": "row-major"},
    "reference": "string",
    "file": "string",
    "texture": "inline",
    "name": {},
    "param": {},
    "names": None,
}


class _Seq(list):
    """Texts of one value's items; in a pattern `{field}` joins them with a space, `{field:SEP}` with SEP, and
    `{field[i]}` is one of them."""

    def __format__(self, spec: str) -> str:
        return (spec or " ").join(self)


class _Ref:
    """A reference in a pattern: `{ref}` the id as a string, `{ref:CATEGORY}` the name `names` gives it in that
    category (the same id always the same name)."""

    def __init__(self, syntax: "Syntax", target: Any):
        self.syntax, self.target = syntax, target

    def __format__(self, spec: str) -> str:
        s = self.syntax
        return s.string(s.names(spec, self.target) if spec and s.names is not None else self.target)


class Names:
    """Names a format can hold: every character the `unsafe` pattern matches replaced, unique per category
    (`base`, `base_2`, ...); an id is named once per category, a missing one (None) gets a fresh name each time."""

    def __init__(self, unsafe: str, replace: str = "_"):
        self.unsafe, self.replace = re.compile(unsafe), replace
        self.map: dict[tuple[str, str], str] = {}
        self.used: dict[str, set[str]] = {}
        # (cat, base) -> the suffix the last search for a free `base_k` ended at: names are never freed, so the
        # next free one is not below it (a search from 2 for each of 100,000 unnamed lights was quadratic).
        self.next: dict[tuple[str, str], int] = {}

    def __call__(self, cat: str, name: str | None) -> str:
        key = (cat, name or "")
        if key in self.map and name is not None:
            return self.map[key]
        base = self.unsafe.sub(self.replace, name or cat.rstrip("s")) or cat.rstrip("s")
        used = self.used.setdefault(cat, set())
        out, k = base, self.next.get((cat, base), 1)
        if k > 1:
            out = f"{base}_{k}"
        while out in used:
            k += 1
            out = f"{base}_{k}"
        self.next[(cat, base)] = k
        used.add(out)
        if name is not None:
            self.map[key] = out
        return out


# The kind of a value of these exact types (the common ones), without the tests below.
_KIND_OF_TYPE = {bool: "bool", np.bool_: "bool", str: "string", int: "integer", np.int64: "integer",
                 float: "float", np.float64: "float"}


def _kind(v: Any) -> str:
    """The value kind a `param` pattern is looked up by: a typed value's kind (`rgb`, `texture`, ...), `node`,
    `bool`, `string`, `integer`, `float`, `strings` or `numbers`."""
    t = type(v)
    kind = _KIND_OF_TYPE.get(t)
    if kind is not None:
        return kind
    if t is list or t is tuple:
        return "strings" if v and all(isinstance(x, str) for x in v) else "numbers"
    if t is np.ndarray and v.ndim > 0 and v.dtype.kind in "biuf":
        return "numbers"
    if isinstance(v, Node):
        return "node"
    if isinstance(v, dict):
        return value_kind(v)
    if isinstance(v, (bool, np.bool_)):
        return "bool"
    if isinstance(v, str):
        return "string"
    if isinstance(v, (list, tuple, np.ndarray)) and np.ndim(v) > 0:
        return "strings" if len(v) and all(isinstance(x, str) for x in v) else "numbers"
    return "integer" if isinstance(v, (int, np.integer)) else "float"


# The keys a value of each kind is looked up by in a `param` entry, most specific first.
_LOOKUP = {"integer": ("integer", "number"), "float": ("float", "number")}


def _pick(entry: Any, kind: str) -> str | None:
    if not isinstance(entry, dict):
        return entry
    for key in (*_LOOKUP.get(kind, (kind,)), "other"):
        if key in entry:
            return entry[key]
    return None


def _scalars(s: "Syntax", v: Any, whole: Any) -> _Seq:
    return _Seq(num(x) for x in np.asarray(v, dtype=np.float64).reshape(-1).tolist())


def _triple(s: "Syntax", v: Any, whole: Any) -> _Seq:
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    return _Seq(num_texts(np.repeat(a, 3) if a.size == 1 else a))


def _pairs(s: "Syntax", v: Any, whole: Any) -> _Seq:
    return _Seq(f"{num(x)}:{num(y)}" for x, y in np.asarray(v, dtype=np.float64).reshape(-1, 2))


#: How each field of a `param` pattern is written from the parameter's value (`whole`: the typed value it is
#: the payload of); `name` and `indent` are the parameter's.
_FIELD_TEXT: dict[str, Any] = {
    "string": lambda s, v, whole: s.string(v),
    "strings": lambda s, v, whole: _Seq(s.string(x) for x in v),
    "number": lambda s, v, whole: num(v),
    "integer": lambda s, v, whole: num(int(v)),
    "numbers": lambda s, v, whole: _Seq(num_texts(v)),
    "scalars": _scalars,
    "integers": lambda s, v, whole: _Seq(num_texts(v, integer=True)),
    "triple": _triple,
    "pairs": _pairs,
    "bool": lambda s, v, whole: s.boolean(v),
    "ref": lambda s, v, whole: _Ref(s, v),
    "matrix": lambda s, v, whole: _Seq(num_texts(s.laid_out(v))),
    "scale": lambda s, v, whole: num(whole.get("scale", 1.0)),
}
#: The fields a `param` pattern may name.
FIELDS = frozenset((*_FIELD_TEXT, "name", "indent"))


def _parse(text: str) -> list[tuple[str, str | None, int | None, str]]:
    """A pattern as (literal text, field, index, format spec) parts; a ValueError for unpaired braces."""
    parts = []
    for literal, field, spec, _ in _string.Formatter().parse(text):
        root, index = None, None
        if field is not None:
            m = re.fullmatch(r"(\w*)(?:\[(\d+)\])?", field)
            root, index = (m.group(1), int(m.group(2)) if m.group(2) else None) if m else (field, None)
        parts.append((literal, root, index, spec or ""))
    return parts


def pattern_problem(text: str) -> str | None:
    """What is wrong with a `param` pattern (a field the writer does not fill, unpaired braces), else None."""
    try:
        parts = _parse(text)
    except ValueError as exc:
        return f"the pattern {text!r} does not parse: {exc}"
    for _, field, _, _ in parts:
        if field is not None and field not in FIELDS:
            return (f"the pattern {text!r} names {{{field}}}, which the writer does not fill "
                    f"(fields: {', '.join(sorted(FIELDS))})")
    return None


# Fields whose text is one string (the others are _Seq or _Ref, written through format()).
_TEXT_FIELDS = frozenset(("name", "indent", "string", "number", "integer", "bool", "scale"))


class _Pattern:
    """One `param` pattern, compiled once into a function of one parameter that computes each field it names
    once and joins the pattern's texts (a ConversionError for a field the writer does not fill)."""

    __slots__ = ("fill",)

    def __init__(self, text: str):
        try:
            parts = _parse(text)
        except ValueError as exc:
            raise ConversionError(f"the writer pattern {text!r} does not parse: {exc}") from None
        fields = sorted({f for _, f, _, _ in parts if f is not None})
        unknown = [f for f in fields if f not in FIELDS]
        if unknown:
            raise ConversionError(f"the writer pattern {text!r} names {{{unknown[0]}}}, which it does not fill")
        body = ["def fill(s, name, v, whole, indent):"]
        for f in fields:
            value = {"name": "s.param_name(name)", "indent": "indent"}.get(f, f"F[{f!r}](s, v, whole)")
            body.append(f"    f_{f} = {value}")
        texts = []
        for literal, field, index, spec in parts:
            if literal:
                texts.append(repr(literal))
            if field is not None:
                ref = f"f_{field}" + (f"[{index}]" if index is not None else "")
                plain = not spec and (index is not None or field in _TEXT_FIELDS)
                texts.append(ref if plain else f"format({ref}, {spec!r})")
        body.append("    return " + (" + ".join(texts) or "''"))
        scope: dict[str, Any] = {"F": _FIELD_TEXT}
        exec("\n".join(body), scope)  # the field names are FIELDS' identifiers, the texts repr()s
        self.fill = scope["fill"]


class Syntax:
    """How each value kind is written, from a rule header's `syntax` table over the defaults above; `fmt` (the
    format's id) names the format in a refusal."""

    def __init__(self, table: dict, scene: NativeScene | None = None, fmt: str = ""):
        self.table = {**_DEFAULTS, **{k: v for k, v in table.items() if k != "note"}}
        self.fmt = fmt
        self.by_id = {n.id: n for n in scene.nodes if n.id} if scene is not None else {}
        spec = self.table["string"]
        self._json = spec.get("escape", "json") == "json"
        self._quote = spec.get("quote", '"')
        self._escapes = dict(spec.get("escapes") or {})
        self._control = spec.get("control")
        special = "".join(sorted(set(self._escapes) | (_C0 if self._control is not None else set())))
        self._special = re.compile(f"[{re.escape(special)}]").search if special else None
        self._repr_arrays = self.table["number"].get("in_arrays") == "repr"
        names = self.table["names"]
        self.names = Names(names["unsafe"], names.get("replace", "_")) if names else None
        self._name_format = self.table["name"].get("format")
        self._hidden = self.table["name"].get("hidden")
        self._slots = self.table["param"].get("slots") or {}
        self._values = self.table["param"].get("values") or {}
        self._patterns: dict[tuple, tuple[_Pattern | None, tuple]] = {}  # (slot, kind) -> its pattern, parsed once
        self._names: dict[str, str] = {}

    def string(self, s: Any) -> str:
        """A quoted string: JSON escaping, or the `escapes` table with `control` for any other C0 character."""
        text = str(s)
        if self._json:
            return json.dumps(text, ensure_ascii=False)
        q = self._quote
        if self._special is None or not self._special(text):
            return f"{q}{text}{q}"
        esc, control = self._escapes, self._control
        return q + "".join(esc[c] if c in esc else control.format(code=ord(c)) if c in _C0 and control is not None
                           else c for c in text) + q

    def number(self, v: Any) -> str:
        return num(v)

    def boolean(self, v: Any) -> str:
        return self.table["bool"][1 if v else 0]

    def array(self, items: list[str]) -> str:
        a = self.table["array"]
        return a["open"] + a["sep"].join(items) + a["close"]

    def numbers(self, v: Any) -> str:
        if self._repr_arrays:
            return self.array(num_texts(np.asarray(v, dtype=np.float64)))
        flat = np.asarray(v, dtype=np.float64).reshape(-1)
        return self.array([num(x) for x in flat.tolist()])

    def laid_out(self, m: Any) -> np.ndarray:
        """A 4x4 (column-vector convention, p' = M p) as 16 numbers, rows first or columns first."""
        a = np.asarray(m, dtype=np.float64).reshape(4, 4)
        if self.table["matrix"].get("layout") == "column-major":
            a = a.T
        return a.reshape(16)

    def matrix(self, m: Any) -> str:
        return self.numbers(self.laid_out(m))

    def rgb(self, c: Any) -> str:
        c = [float(x) for x in np.asarray(c, dtype=np.float64).reshape(-1)]
        if len(c) == 1:
            c = c * 3
        if self.table["rgb"] == "gray_or_array" and c[0] == c[1] == c[2]:
            return num(c[0])
        return self.numbers(c)

    def obj(self, pairs: list[tuple[str, str]]) -> str:
        o = self.table["object"]
        return o["open"] + o["sep"].join(f"{self.string(k)}{o['pair']}{v}" for k, v in pairs) + o["close"]

    def node(self, n: Node) -> str:
        """A node written inline as an object: its type, then its parameters."""
        return self.obj([(self.table["object"]["type_key"], self.string(n.type)), *self.pairs(n)])

    def pairs(self, n: Node) -> list[tuple[str, str]]:
        """The written parameters of `n` as (name, value) for an object; one with no value (a reference the
        exporter could not write, reported there) is left out."""
        return [(k, self.value(p)) for k, p in n.params.items() if p.value is not None]

    def value(self, p: Any) -> str:
        """One parameter (a Param or a bare value) as an object's value."""
        slot, v = (p.type, p.value) if isinstance(p, Param) else (None, p)
        if isinstance(v, dict) and "native" in v:
            slot, v = v["native"], v["value"]
        if isinstance(v, Node):
            return self.node(v)
        if isinstance(v, dict):
            if "rgb" in v:
                return self.rgb(v["rgb"])
            if "texture" in v:
                target = self.by_id.get(v["texture"])
                if self.table["texture"] == "inline" and target is not None:
                    return self.node(target)
                return self.string(v["texture"])
            for key in ("ref", "medium"):
                if key in v:
                    return self.string(v[key])
            if "file" in v:
                return self.string(v["file"])
            raise ConversionError(f"cannot write a {next(iter(v), '?')} value in this format")
        if isinstance(v, (bool, np.bool_)):
            return self.boolean(v)
        if isinstance(v, str):
            return self.string(v)
        if isinstance(v, np.ndarray) and v.shape == (4, 4) or slot == "matrix":
            return self.matrix(v)
        if isinstance(v, (list, tuple, np.ndarray)):
            if len(v) and all(isinstance(x, str) for x in v):
                return self.array([self.string(x) for x in v])
            return self.numbers(v)
        if slot == "integer":
            return num(int(v))
        return self.number(v)

    # Typed parameter lists: the `param` table.

    def param_name(self, name: str) -> str:
        """A parameter's name as `name.format` writes it (`{string}`: quoted); a `name.hidden` one as nothing."""
        text = self._names.get(name)
        if text is None:
            if self._hidden and name.startswith(self._hidden):
                text = ""
            else:
                text = self._name_format.format(string=self.string(name)) if self._name_format else name
            self._names[name] = text
        return text

    def param(self, name: str, p: Any, indent: str = "") -> str | None:
        """One parameter as the `param` table writes it: a typed value by its kind's pattern in `values` (a text,
        or `pattern` with the `fixed` values it requires of the value's other keys); another value by its slot's
        pattern in `slots` (a text, or texts per value kind), else by its kind's pattern in `values`. `indent`
        is the pattern's `{indent}` (a pattern of several lines). None for no value; a ConversionError when no
        pattern says it, and for a nested node, which the template writes itself (param_lines)."""
        slot, v = (p.type, p.value) if isinstance(p, Param) else (None, p)
        if isinstance(v, dict) and "native" in v:
            slot, v = v["native"], v["value"]
        if v is None:
            return None
        kind = _kind(v)
        typed = isinstance(v, dict)
        key = (None if typed else slot, kind)
        found = self._patterns.get(key)
        if found is None:
            found = self._patterns[key] = self._pattern(slot, kind, typed)
        pattern, fixed = found
        if pattern is None:
            if kind == "node":
                raise ConversionError(f"parameter {name!r}: no {self.fmt} syntax for a nested object here")
            if typed:
                raise ConversionError(f"parameter {name!r}: a {kind} value needs a rule converter for {self.fmt}")
            raise ConversionError(f"parameter {name!r}: no {self.fmt} syntax for slot {slot!r}")
        if not typed:
            return pattern.fill(self, name, v, v, indent)
        for k, want in fixed:
            if k in v and v[k] != want:
                raise ConversionError(f"parameter {name!r}: {self.fmt} writes a {kind} value only with {k} {want}; "
                                      "the rule table must convert it")
        return pattern.fill(self, name, v[kind], v, indent)

    def _pattern(self, slot: str | None, kind: str, typed: bool) -> tuple[_Pattern | None, tuple]:
        """The parsed pattern for a value of `kind` in `slot` (see param) and the fixed values it requires."""
        if kind == "node":
            return None, ()
        text = _pick(self._values, kind) if typed else _pick(self._slots.get(slot), kind)
        if text is None and not typed:
            text = _pick(self._values, kind)
        fixed: tuple = ()
        if isinstance(text, dict):
            fixed, text = tuple((text.get("fixed") or {}).items()), text["pattern"]
        return (_Pattern(text) if text is not None else None), fixed

    def params(self, n: Node | None, sep: str = " ", skip: Iterable[str] = (), float_operands: bool = False) -> str:
        """The parameter list of `n`, each as `param` writes it, joined by `sep`. `float_operands`: a colour slot
        (`spectrum`) of `n` holds a float (a colour as its mean), for a float texture whose operands the renderer
        reads as floats."""
        if n is None:
            return ""
        texts = []
        for k, p in n.params.items():
            if k in skip:
                continue
            text = self.param(k, _as_float(p) if float_operands else p)
            if text is not None:
                texts.append(text)
        return sep.join(texts)

    def param_lines(self, n: Node, indent: str = "") -> list[str | Node]:
        """Each written parameter of `n` as `param` writes it, with `indent`; a nested node (which the template
        writes as an element of its own) as the node."""
        out: list[str | Node] = []
        for k, p in n.params.items():
            v = p.value
            if isinstance(v, dict) and "native" in v:
                v = v["value"]
            if isinstance(v, Node):
                out.append(v)
                continue
            text = self.param(k, p, indent)
            if text is not None:
                out.append(text)
        return out

    def props(self, n: Node | None, prefix: str = "", skip: Iterable[str] = ()) -> list[tuple[str, str]]:
        """(prefix + name, value) of each written parameter of `n`, for `key = value` lines; a parameter with a
        hidden name (`name.hidden`), which such a line cannot say, is left out."""
        if n is None:
            return []
        out = []
        for k, p in n.params.items():
            if k in skip or (self._hidden and k.startswith(self._hidden)):
                continue
            text = self.param(k, p)
            if text is not None:
                out.append((prefix + k, text))
        return out


def _as_float(p: Param) -> Param:
    """A colour slot's value as a float: a colour's mean, a number as itself; any other parameter unchanged."""
    v = p.value
    if p.type == "spectrum" and isinstance(v, dict) and "rgb" in v:
        return Param("float", float(np.mean(v["rgb"])), p.loc)
    if p.type == "spectrum" and isinstance(v, (int, float)) and not isinstance(v, bool):
        return Param("float", float(v), p.loc)
    return p


_EYE = np.eye(4)
# np.allclose's default tolerance against the identity: |m - I| <= atol + rtol * |I|.
_CLOSE_TO_EYE = 1e-8 + 1e-5 * _EYE


def is_identity(m: Any, close: bool = False) -> bool:
    """No transform, or exactly the identity (`close`: within numpy's default tolerance of it, as np.allclose
    says, here without its per-call overhead, which a scene of many shapes paid once per shape)."""
    if m is None:
        return True
    a = np.asarray(m, dtype=np.float64)
    if not close:
        return bool(np.array_equal(a, _EYE))
    return bool((np.abs(a - _EYE) <= _CLOSE_TO_EYE).all())


def look_at(camera_from_world: Any, mirror: bool = False) -> str | None:
    """A camera matrix (world to camera) as the 9 numbers of a look-at (eye, target, up; each three separated by
    two spaces) when it is one, after a mirror in x when `mirror`; else None."""
    m = np.asarray(camera_from_world, dtype=np.float64)
    if mirror:
        m = np.diag([-1.0, 1.0, 1.0, 1.0]) @ m
    try:
        world = transforms.inverse(m)
    except ValueError:
        return None
    r = world[:3, :3]
    if not (transforms.is_rigid(world, 1e-9) and transforms.det(r) > 0 and np.allclose(world[3], [0, 0, 0, 1])):
        return None
    eye, d, up = world[:3, 3], r[:, 2], r[:, 1]
    # Two inversions leave ~1e-16 noise; 15 significant digits keep every real digit.
    tidy = [np.array([float(f"{x:.15g}") for x in v]) for v in (eye, eye + d, up)]
    try:
        rebuilt = transforms.inverse(transforms.look_at_to_world(*tidy))
    except ValueError:  # an eye so far out that eye + dir rounds to eye (1e20): the matrix form says it
        return None
    if not np.allclose(rebuilt, m, rtol=1e-9, atol=1e-9):
        return None
    return "  ".join(" ".join(num_texts(v)) for v in tidy)


def grouped(found: Iterable[Node], key: str) -> dict[Any, list[Node]]:
    """The nodes that have `extra[key]`, grouped by its value in order of first appearance."""
    out: dict[Any, list[Node]] = {}
    for n in found:
        if key in n.extra:
            out.setdefault(n.extra[key], []).append(n)
    return out


def ungrouped(found: Iterable[Node], key: str) -> list[Node]:
    """The nodes without `extra[key]`."""
    return [n for n in found if key not in n.extra]


def _render(native: NativeScene, source: str, stem: str, template: str, s: Syntax, **extra: Any) -> str:
    """One template rendered for `native`. The filters are the overlay's own (Jinja's overlay shares its parent's
    dict: writing into it would leave this scene's Syntax in the shared environment, and hand it to another
    thread's render). What the render leaves in cycles (a macro and its context, the overlay and the templates
    it cached) is emptied at the end, so that the scene is freed as soon as its writer is done with it, not when
    the cyclic collector next runs (engine.gc_paused)."""
    env = environment().overlay()
    env.filters = {**env.filters, "value": s.value, "string": s.string, "matrix": s.matrix, "rgb": s.rgb,
                   "numbers": s.numbers, "node": s.node, "comment": comment_text, "number": num}

    def nodes(kind: str) -> list[Node]:
        return native.of_kind(kind)

    def single(kind: str) -> Node | None:
        found = native.of_kind(kind)
        return found[0] if found else None

    def pairs(*found: Node | None) -> Iterator[tuple[str, str]]:
        """The written parameters of one or more nodes, in order (a shape's and its emitter's)."""
        for n in found:
            if n is not None:
                yield from s.pairs(n)

    tpl = env.get_template(template)
    ctx = tpl.new_context(dict(
        scene=native, source=source, stem=stem, nodes=nodes, single=single, pairs=pairs, by_id=s.by_id, obj=s.obj,
        param=s.param, params=s.params, param_lines=s.param_lines, props=s.props, names=s.names, string=s.string,
        matrix=s.matrix, look_at=look_at, is_identity=is_identity, grouped=grouped, ungrouped=ungrouped, **extra))
    try:
        return env.concat(tpl.root_render_func(ctx))  # Template.render's own two steps
    except Exception:
        env.handle_exception()  # raises the error, located in the template, as Template.render does
        raise
    finally:
        ctx.vars.clear()
        ctx.parent.clear()
        env.filters = {}
        env.cache.clear()


def write(native: NativeScene, source: str, stem: str, spec: dict, syntax: dict,
          fmt: str = "") -> str | list[tuple[str, str]]:
    """The scene text of `native` through the header's `write` entry (`template`, or `files`: one template per
    output file, each rendered with its `suffix`; `vars`: fixed template variables) and its `syntax` table;
    (suffix, text) pairs for several files."""
    s = Syntax(syntax, native, fmt)  # one Syntax: a name given in one file is the same in the next
    extra = dict(spec.get("vars") or {})
    if "files" not in spec:
        return _render(native, source, stem, spec["template"], s, **extra)
    return [(f["suffix"], _render(native, source, stem, f["template"], s, suffix=f["suffix"], **extra))
            for f in spec["files"]]
