"""The conversion report: what happened to every element and parameter.

Each entry is `exact`, `converted` (with the converter), `approximated` (with
the reason) or `dropped` (with the reason), with the source location, so a
user can see where a converted scene may differ from the original.
"""
from __future__ import annotations

import json
from collections import Counter
from dataclasses import asdict, dataclass, field
from typing import Any

STATUSES = ("exact", "converted", "approximated", "dropped")


@dataclass
class Entry:
    stage: str  # import | export | pass
    element: str
    status: str
    param: str | None = None
    converter: str | None = None
    reason: str | None = None
    source: str | None = None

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
        return {
            "source": self.source,
            "from": self.source_format,
            "to": self.target_format,
            "outputs": self.outputs,
            "summary": {s: self.counts().get(s, 0) for s in STATUSES},
            "entries": [asdict(e) for e in self.entries],
            "accuracy": self.accuracy,
            "step_totals": self.step_totals(),
            "steps": [dict(r, seconds=round(r["seconds"], 6)) for r in self.steps],
        }

    def step_totals(self) -> dict[str, dict[str, Any]]:
        """Per kind of expensive step: computed, reused and seconds (engine/steps.py)."""
        from .engine.steps import totals

        return {k: dict(v, seconds=round(v["seconds"], 6)) for k, v in totals(self.steps).items()}

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=1)

    def summary(self, max_lines: int = 20) -> str:
        """A short human summary for stderr: counts, then the lossy entries."""
        c = self.counts()
        head = f"{self.source} ({self.source_format} -> {self.target_format}): " + ", ".join(
            f"{c.get(s, 0)} {s}" for s in STATUSES)
        lossy = self.lossy()
        lines = [head]
        spent = [f"{k} {v['computed']}" + (f" (+{v['reused']} reused)" if v["reused"] else "") + f" {v['seconds']:.3f} s"
                 for k, v in self.step_totals().items() if v["computed"] or v["reused"]]
        if spent:
            lines.append("  expensive steps: " + "; ".join(spent))
        lines += ["  " + e.line() for e in lossy[:max_lines]]
        if len(lossy) > max_lines:
            lines.append(f"  ... {len(lossy) - max_lines} more approximated or dropped (see --report)")
        return "\n".join(lines)
