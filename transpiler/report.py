"""The conversion report: what happened to every element and parameter.

Each entry is `exact`, `converted` (with the converter), `approximated` (with
the reason) or `dropped` (with the reason), with the source location, so a
user can see where a converted scene may differ from the original.
"""
from __future__ import annotations

import json
import os
import re
from collections import Counter
from dataclasses import dataclass, field
from functools import lru_cache
from json.encoder import encode_basestring_ascii as _json_str
from pathlib import Path
from typing import IO, Any, Iterator

STATUSES = ("exact", "converted", "approximated", "dropped")


#: The fields of an entry, in the order the JSON report writes them.
ENTRY_FIELDS = ("stage", "element", "status", "param", "converter", "reason", "source")
#: Entries written to the JSON report per `write` call: large enough to amortise the call, small enough that the
#: text in flight stays a few megabytes.
_CHUNK = 4096


@dataclass
class Entry:
    stage: str  # import | export | pass
    element: str
    status: str
    param: str | None = None
    converter: str | None = None
    reason: str | None = None
    source: str | None = None

    def json(self) -> str:
        """The entry as one compact JSON object (the keys of ENTRY_FIELDS, in that order), as `json.dumps` of its
        dict writes it; a large report writes a million of these, so no dict is built."""
        return '{"stage": %s, "element": %s, "status": %s, "param": %s, "converter": %s, "reason": %s, ' \
            '"source": %s}' % (_json_str(self.stage), _json_str(self.element), _json_str(self.status),
                               _json_or_null(self.param), _json_or_null(self.converter), _json_or_null(self.reason),
                               _json_or_null(self.source))

    def line(self) -> str:
        what = self.element + (f" parameter {self.param!r}" if self.param else "")
        how = f" by {self.converter}" if self.converter else ""
        why = f": {self.reason}" if self.reason else ""
        where = f"{self.source}: " if self.source else ""
        return f"{where}{self.status}{how}: {what}{why}"


@dataclass
class Report:
    source: str = ""
    source_format: str = ""
    target_format: str = ""
    entries: list[Entry] = field(default_factory=list)
    outputs: list[str] = field(default_factory=list)
    # expensive steps (engine/steps.py): one dict per run, with its kind, converter, element, seconds, cached
    steps: list[dict[str, Any]] = field(default_factory=list)
    # the accuracy level and every knob's value used by the export (transpiler/accuracy.py)
    accuracy: dict[str, Any] = field(default_factory=dict)

    def add(self, stage: str, element: str, status: str, param: str | None = None,
            converter: str | None = None, reason: str | None = None, source: str | None = None) -> None:
        assert status in STATUSES, status
        self.entries.append(Entry(stage, element, status, param, converter, reason, source))

    def counts(self) -> Counter:
        return Counter(e.status for e in self.entries)

    def lossy(self) -> list[Entry]:
        return [e for e in self.entries if e.status in ("approximated", "dropped")]

    def to_dict(self) -> dict[str, Any]:
        """The report as plain data (what the JSON report holds)."""
        d = self._head()
        d["entries"] = [dict(zip(ENTRY_FIELDS, (e.stage, e.element, e.status, e.param, e.converter, e.reason,
                                                 e.source))) for e in self.entries]
        return d

    def _head(self) -> dict[str, Any]:
        """`to_dict` with its entries as an empty list: the part a streamed JSON report writes in one go."""
        counts = self.counts()
        return {
            "source": self.source,
            "from": self.source_format,
            "to": self.target_format,
            "outputs": self.outputs,
            "summary": {s: counts.get(s, 0) for s in STATUSES},
            "entries": [],
            "accuracy": self.accuracy,
            "step_totals": self.step_totals(),
            "steps": [dict(r, seconds=round(r["seconds"], 6)) for r in self.steps],
        }

    def step_totals(self) -> dict[str, dict[str, Any]]:
        """Per kind of expensive step: computed, reused and seconds (engine/steps.py)."""
        from .engine.steps import totals

        return {k: dict(v, seconds=round(v["seconds"], 6)) for k, v in totals(self.steps).items()}

    def to_json(self) -> str:
        """The report as JSON text (what `write_json` writes, without its final newline)."""
        return "".join(self._json_chunks())[:-1]

    def write_json(self, path: str | os.PathLike[str] | IO[str]) -> None:
        """Write the report as JSON to `path` (a file name or an open text file), streamed: the entries go out in
        chunks, so a report of a million entries never exists as one string."""
        if isinstance(path, (str, os.PathLike)):
            with Path(path).open("w", encoding="utf-8") as fp:
                self.write_json(fp)
            return
        for chunk in self._json_chunks():
            path.write(chunk)

    def _json_chunks(self) -> Iterator[str]:
        """The JSON text in pieces, ending with a newline: the document of `to_dict` laid out by
        `json.dumps(indent=1)`, except that each entry is one compact line (a large report is mostly entries;
        one line each keeps it greppable and its writing a string format per entry)."""
        text = json.dumps(self._head(), indent=1)
        before, after = text.split('\n "entries": [],\n', 1)
        if not self.entries:
            yield before + '\n "entries": [],\n' + after + "\n"
            return
        yield before + '\n "entries": [\n'
        entries = self.entries
        for i in range(0, len(entries), _CHUNK):
            yield ",\n".join(["  " + e.json() for e in entries[i:i + _CHUNK]]) \
                + (",\n" if i + _CHUNK < len(entries) else "\n")
        yield " ],\n" + after + "\n"

    def summary(self, max_groups: int = 20) -> str:
        """A short human summary for stderr: the counts, the expensive steps, then the approximated and dropped
        entries grouped by (status, reason), those that change the image first (`groups`), each group with its
        count and its first locations; paths are relative to the input's folder. `--report` and `-v` keep every
        entry."""
        c = self.counts()
        head = f"{self.source} ({self.source_format} -> {self.target_format}): " + ", ".join(
            f"{c.get(s, 0)} {s}" for s in STATUSES)
        lines = [head]
        spent = [f"{k} {v['computed']}" + (f" (+{v['reused']} reused)" if v["reused"] else "") + f" {v['seconds']:.3f} s"
                 for k, v in self.step_totals().items() if v["computed"] or v["reused"]]
        if spent:
            lines.append("  expensive steps: " + "; ".join(spent))
        groups = self.groups()
        base = _base_of(self.source)
        for g in groups[:max_groups]:
            lines += ["  " + ln for ln in g.lines(base)]
        if len(groups) > max_groups:
            rest = groups[max_groups:]
            lines.append(f"  ... {len(rest)} more kinds ({sum(len(g.entries) for g in rest)} entries) approximated or "
                         "dropped (--report FILE or -v lists every entry)")
        return "\n".join(lines)

    def groups(self) -> list["Group"]:
        """The approximated and dropped entries grouped by (status, reason), a reason's file names and figures
        set aside, in the order of `Group.rank`: what changes the image first, then the render settings, then
        what no pixel shows; within a tier whole elements before parameters, approximations before drops,
        larger groups first, then the order of the file."""
        by_key: dict[tuple, Group] = {}
        for e in self.lossy():
            template, _ = _split_variable(e.reason or "")
            # ids and the like form their own groups, which no pixel shows (NO_IMAGE_PARAMS)
            key = (e.status, template, e.converter if not e.reason else None, e.param in NO_IMAGE_PARAMS)
            if key not in by_key:
                by_key[key] = Group(e.status, template, [])
            by_key[key].entries.append(e)
        order = {id(g): i for i, g in enumerate(by_key.values())}
        return sorted(by_key.values(), key=lambda g: (*g.rank(), -len(g.entries), order[id(g)]))

    def entry_lines(self) -> list[str]:
        """Every entry as one line, in the order of the report, paths relative to the input's folder (`-v`)."""
        base = _base_of(self.source)
        return [_relative(e.line(), base) for e in self.entries]


#: Element classes whose loss shows in the rendered picture; the others (integrator, sampler, film, filter,
#: accelerator, and `scene`, the readers' notes on render settings) change how it is rendered.
CONTENT_CLASSES = frozenset(("material", "texture", "light", "shape", "medium", "camera", "instance", "object"))
#: Parameters and reasons (of the rule tables and the exporter) for losses no pixel shows: object and light-group
#: ids, sampling hints, elements nothing references, a transformation's record kept beside its baked matrix.
NO_IMAGE_PARAMS = frozenset(("id",))
NO_IMAGE_REASONS = ("no shape or material references it", "sampling hint", "sampling option", "ids are not converted",
                    "light groups are not converted", "a record of a baked transformation")


@dataclass
class Group:
    """Approximated or dropped entries that share a status and a reason (their file names and figures aside)."""

    status: str
    template: str  # the reason, its variable parts (paths, numbers) as {}
    entries: list[Entry]

    def rank(self) -> tuple[int, int, int]:
        """(tier, element 0 / parameter 1, approximated 0 / dropped 1); tier 0 changes the image, 1 is a render
        setting, 2 shows in no pixel (NO_IMAGE_PARAMS, NO_IMAGE_REASONS)."""
        first = self.entries[0]
        kind = first.element.split(" ", 1)[0]
        if all(e.param in NO_IMAGE_PARAMS for e in self.entries) or any(r in self.template for r in NO_IMAGE_REASONS):
            tier = 2
        else:
            tier = 0 if kind in CONTENT_CLASSES else 1
        whole = all(e.param is None for e in self.entries)
        return tier, 0 if whole else 1, 0 if self.status == "approximated" else 1

    def lines(self, base: tuple[str, ...]) -> list[str]:
        """One line for a single entry (as `Entry.line`); for several, the count and what they share, then the
        first three locations with what differs between them."""
        if len(self.entries) == 1:
            return [_relative(self.entries[0].line(), base)]
        es = self.entries
        what = _common([e.element for e in es]) or _common([_unnamed(e.element) for e in es]) \
            or _common([e.element.split(" ", 1)[0] for e in es])
        param = _common([e.param for e in es])
        conv = _common([e.converter for e in es])
        parts = [_split_variable(e.reason or "")[1] for e in es]
        shared = [_common([p[i] for p in parts]) for i in range(len(parts[0]))]
        reason = self.template.format(*(s if s is not None else "..." for s in shared))
        label = (what or "") + (f" parameter {param!r}" if param else "")
        head = f"{self.status} x{len(es)}" + (f" by {conv}" if conv else "") + (f": {label}" if label else "") \
            + (f": {reason}" if reason else "")
        shown = []
        for e, p in zip(es[:3], parts):
            diff = [e.element] if e.element != what else []
            diff += [repr(e.param)] if e.param and not param else []
            diff += [v for v, s in zip(p, shared) if s is None]
            shown.append(" ".join([e.source or "(no location)", *diff]))
        more = f"; ... {len(es) - 3} more" if len(es) > 3 else ""
        return [_relative(head, base), "    at " + _relative("; ".join(shown), base) + more]


# Variable parts of a reason: a path or file name (with a folder or an extension), or a number.
_VARIABLE = re.compile(r"(?:/|\.{1,2}/)?(?:[\w.+-]+/)+[\w.+-]+|\b[\w+-]+\.(?:[A-Za-z][A-Za-z0-9]{1,4})\b(?!\()"
                       r"|(?<![\w.])[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?(?!\w)")


def _json_or_null(value: str | None) -> str:
    """A JSON string, or null for None."""
    return "null" if value is None else _json_str(value)


@lru_cache(maxsize=1 << 16)
def _split_variable(reason: str) -> tuple[str, tuple[str, ...]]:
    """A reason as a template (`{}` for each path or number) and the values taken out; cached, since a large
    scene repeats a few reasons many thousand times and the pattern is slow on long reasons."""
    values: list[str] = []

    def take(m: re.Match) -> str:
        values.append(m.group(0))
        return "{}"

    return _VARIABLE.sub(take, reason.replace("{", "{{").replace("}", "}}")), tuple(values)


def _common(values: list) -> Any:
    """The value all items share, else None."""
    return values[0] if values and all(v == values[0] for v in values) else None


def _unnamed(element: str) -> str:
    """`material 'Floor' (diffuse)` without its name: `material (diffuse)`."""
    return re.sub(r" '.*' \(", " (", element, count=1)


def _base_of(source: str) -> tuple[str, ...]:
    """The input's folder, absolute and as given, each with a trailing separator: what `_relative` takes off."""
    if not source:
        return ()
    given = os.path.dirname(source)
    folders = {os.path.dirname(os.path.abspath(source))} | ({given} if given else set())
    return tuple(sorted((f.rstrip(os.sep) + os.sep for f in folders), key=len, reverse=True))


def _relative(text: str, base: tuple[str, ...]) -> str:
    """text with every path inside the input's folder (absolute or as given) made relative to it: the folder is
    taken off where a path starts (not inside another path: `src/scenes/x` keeps its `scenes/`)."""
    for b in base:
        text = _folder_pattern(b).sub("", text)
    return text


@lru_cache(maxsize=64)
def _folder_pattern(folder: str) -> re.Pattern[str]:
    """The pattern `_relative` takes off for one folder, compiled once (`-v` applies it to every entry)."""
    return re.compile(r"(?<![\w./-])" + re.escape(folder))
