"""The JSON report: the document of `Report.to_dict`, each entry one compact line, written in chunks."""
from __future__ import annotations

import io
import json

from transpiler.report import ENTRY_FIELDS, Report


def _report(n: int) -> Report:
    r = Report(source="in/scene.pbrt", source_format="pbrt-v3", target_format="mitsuba-3", outputs=["o/s.xml"])
    for i in range(n):
        r.add("import", f"shape 'é\"{i}' (sphere)", ("exact", "dropped")[i % 2], param="radius" if i % 3 else None,
              reason="a\\b\n" if i % 2 else None, source=f"in/scene.pbrt:{i}:1")
    return r


def test_the_json_holds_what_to_dict_holds_and_each_entry_is_one_line(tmp_path):
    r = _report(10_000)  # more than one chunk
    text = r.to_json()
    assert json.loads(text) == r.to_dict()
    assert list(json.loads(text)["entries"][0]) == list(ENTRY_FIELDS)
    lines = text.splitlines()
    assert sum(ln.startswith('  {"stage": ') for ln in lines) == len(r.entries)
    r.write_json(tmp_path / "r.json")
    assert (tmp_path / "r.json").read_text(encoding="utf-8") == text + "\n"
    buf = io.StringIO()
    r.write_json(buf)
    assert buf.getvalue() == text + "\n"


def test_an_empty_report_is_what_json_dumps_writes():
    r = Report("x.pbrt", "pbrt-v3", "pbrt-v4")
    assert r.to_json() == json.dumps(r.to_dict(), indent=1)
