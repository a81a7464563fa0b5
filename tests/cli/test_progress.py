"""The conversion's progress bar (transpiler/progress.py): shown on a terminal, hidden by -q and whenever stderr
is not a terminal, so tests, pipes and logs see nothing."""
from __future__ import annotations

import io
import subprocess
import sys

from conftest import ROOT, SCENES
import transpiler
from transpiler import progress


class FakeTTY(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_hidden_when_stderr_is_not_a_terminal(tmp_path):
    res = subprocess.run([sys.executable, "-m", "transpiler", "convert", str(SCENES / "cornell-box.pbrt"), "--to",
                          "mitsuba-3", "-o", str(tmp_path / "o")], capture_output=True, text=True,
                         env={"PYTHONPATH": str(ROOT)})
    assert res.returncode == 0, res.stderr
    assert "\r" not in res.stderr and "export" not in res.stderr.splitlines()[0]
    stream = io.StringIO()  # not a terminal
    with progress.showing(progress.Bar(stream=stream, delay=0, interval=0.01)):
        transpiler.convert(SCENES / "cornell-box.pbrt", tmp_path / "o2", "pbrt-v4")
    assert stream.getvalue() == ""


def test_shown_on_a_terminal_and_erased_at_the_end(tmp_path):
    stream = FakeTTY()
    bar = progress.Bar(stream=stream, delay=0, interval=0.001)
    with progress.showing(bar):
        progress.advance("export", 3, 4)
        bar.draw()
        transpiler.convert(SCENES / "cornell-box.pbrt", tmp_path / "o", "mitsuba-3")
    text = stream.getvalue()
    assert "[" + "#" * 18 + "......] export 3/4" in text
    assert text.endswith("\r") and text.rstrip("\r").split("\r")[-1].strip() == ""  # the last draw erases the line


def test_quiet_or_disabled_writes_nothing_and_force_shows_anywhere():
    for bar in (progress.Bar(stream=FakeTTY(), enabled=False, delay=0), progress.Bar(stream=io.StringIO(), delay=0)):
        with progress.showing(bar):
            progress.stage("reading x.pbrt")
            bar.draw()
        assert bar.stream.getvalue() == ""
    forced = progress.Bar(stream=io.StringIO(), force=True, delay=0)
    with progress.showing(forced):
        progress.stage("reading x.pbrt")
        forced.draw()
    assert "reading x.pbrt..." in forced.stream.getvalue()


def test_nothing_is_drawn_before_the_delay():
    bar = progress.Bar(stream=FakeTTY(), delay=60)
    with progress.showing(bar):
        bar.draw()
    assert bar.stream.getvalue() == ""
