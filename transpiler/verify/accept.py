"""Acceptance by the target's own renderer: does the renderer take the file we wrote?

`accept(fmt, scene, workdir)` asks the renderer of `fmt` to read `scene` and render a token image:
- pbrt-v4: `pbrt --spp 1 --pixelbounds 0,8,0,8` (an 8 x 8 pixel window, src/pbrt/film.cpp lets the command
  line's bounds win over the file's); an `Error:` line counts as a refusal, as pbrt-v4 prints some errors
  (src/pbrt/util/error.cpp Error) and goes on;
- pbrt-v3: `pbrt3 --cropwindow` on an 8 x 8 pixel window at 1 sample per pixel. pbrt-v3's Film takes its own
  `cropwindow` over the command line's and has no `--spp` (src/core/film.cpp CreateFilm), so a copy of the main
  file without the film's crop window and with the sampler's counts set to 1 is rendered beside links to the
  scene folder's entries; pbrt-v3 exits 0 after printing `Error:` lines (src/core/error.cpp), which count as a
  refusal;
- Mitsuba 3: `mitsuba.load_file` of the file as it is, then one sample per pixel at 16 x 12 with its own
  integrator (a worker process);
- LuxCore: `pyluxcore.RenderConfig` of the .cfg as it is, then one pass at 32 x 24 (a worker process);
- LuxRender 1.x: LuxCore's own importer `pyluxcore.ParseLXS`, then one pass of what it gives (a fresh worker
  process per file: a failed ParseLXS leaves pyluxcore's parser state broken);
- Mitsuba 0.6: no renderer here; the file must be valid against the structure of Mitsuba 0.6's own XML schema
  (`verify/mitsuba06_schema.py`), which Mitsuba 0.6 validates every scene against before loading it.
"""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

#: Longest a renderer may take to accept one file.
ACCEPT_TIMEOUT_S = 600
#: The pixel window pbrt renders, and the film sizes of the Mitsuba 3 and LuxCore renders.
PBRT_WINDOW = 8
MITSUBA3_SIZE = (16, 12)
LUXCORE_SIZE = (32, 24)

_ANSI = re.compile(r"\x1b\[[0-9;]*m")
_ERROR_LINE = re.compile(r"(?:^|: )Error: ")


@dataclass(frozen=True)
class Acceptance:
    """One renderer's answer for one file: accepted, refused (with the renderer's own first error line), or
    not judged here (`accepted` None, `message` says why)."""

    format: str
    scene: str
    accepted: bool | None
    message: str = ""
    seconds: float = 0.0

    def to_dict(self) -> dict:
        return {"format": self.format, "scene": self.scene, "accepted": self.accepted, "message": self.message,
                "seconds": round(self.seconds, 3)}


def _one_line(text: str, limit: int = 400) -> str:
    line = " ".join(_ANSI.sub("", text).split())
    return line if len(line) <= limit else line[:limit - 3] + "..."


def pbrt_executable(fmt: str, executable: str | None = None) -> str | None:
    """The pbrt-v4 (`pbrt`) or pbrt-v3 (`pbrt3`) executable: the one named, else the one on PATH."""
    if executable:
        return executable if Path(executable).is_file() or shutil.which(executable) else None
    return shutil.which("pbrt" if fmt == "pbrt-v4" else "pbrt3")


def unavailable(fmt: str, *, pbrt: str | None = None, pbrt3: str | None = None) -> str | None:
    """Why files of `fmt` cannot be judged here, or None when they can."""
    import importlib.util

    if fmt in ("pbrt-v4", "pbrt-v3"):
        named = pbrt if fmt == "pbrt-v4" else pbrt3
        if pbrt_executable(fmt, named) is None:
            exe = named or ("pbrt" if fmt == "pbrt-v4" else "pbrt3")
            return f"no {fmt} executable {exe!r} found (bash ../shared/renderers/install.sh links one)"
        return None
    module = {"mitsuba-3": "mitsuba", "luxcore": "pyluxcore", "luxrender": "pyluxcore"}.get(fmt)
    if module is not None:
        if importlib.util.find_spec(module) is None:
            return f"the {module!r} package is not installed (pip install 'transpiler[verify]')"
        return None
    if fmt == "mitsuba-0.6":
        return None
    return f"no judge for {fmt}"


def accept(fmt: str, scene: str | os.PathLike, workdir: str | os.PathLike, *, pbrt: str | None = None,
           pbrt3: str | None = None, timeout: float = ACCEPT_TIMEOUT_S) -> Acceptance:
    """Ask the renderer of `fmt` to read `scene` and render a token image; see the module docstring."""
    scene = Path(scene).resolve()
    workdir = Path(workdir)
    why = unavailable(fmt, pbrt=pbrt, pbrt3=pbrt3)
    if why:
        return Acceptance(fmt, str(scene), None, why)
    workdir.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    try:
        if fmt == "pbrt-v4":
            ok, msg = _accept_pbrt_v4(scene, workdir, pbrt_executable(fmt, pbrt), timeout)
        elif fmt == "pbrt-v3":
            ok, msg = _accept_pbrt_v3(scene, workdir, pbrt_executable(fmt, pbrt3), timeout)
        elif fmt == "mitsuba-0.6":
            from .mitsuba06_schema import validate_file

            problems = validate_file(scene)
            ok, msg = not problems, (problems[0] if problems else "")
        else:
            ok, msg = _accept_in_worker(fmt, scene, workdir, timeout)
    except subprocess.TimeoutExpired:
        ok, msg = False, f"timed out after {timeout:.0f} s"
    return Acceptance(fmt, str(scene), ok, msg, time.perf_counter() - t0)


def _refusal(proc: subprocess.CompletedProcess, out: Path) -> str | None:
    """The renderer's own message when a pbrt run refused the file, else None."""
    text = _ANSI.sub("", proc.stderr or "") + _ANSI.sub("", proc.stdout or "")
    errors = [ln.strip() for ln in text.splitlines() if _ERROR_LINE.search(ln)]
    if errors:
        return _one_line(errors[0])
    if proc.returncode != 0:
        lines = [ln for ln in text.strip().splitlines() if ln.strip()]
        tail = lines[-1] if lines else ""
        code = proc.returncode
        what = f"killed by signal {-code}" if code < 0 else f"exit status {code}"
        return _one_line(f"{what}{': ' + tail if tail else ''}")
    if not out.is_file():
        return "no image was written"
    return None


def _accept_pbrt_v4(scene: Path, workdir: Path, exe: str | None, timeout: float) -> tuple[bool, str]:
    with tempfile.TemporaryDirectory(prefix="accept-pbrt4-", dir=workdir) as tmp:
        out = Path(tmp) / "accept.exr"
        w = PBRT_WINDOW
        proc = subprocess.run([exe, "--quiet", "--nthreads", "1", "--spp", "1", "--pixelbounds", f"0,{w},0,{w}",
                               "--outfile", str(out), scene.name], cwd=scene.parent,
                              capture_output=True, text=True, timeout=timeout, errors="replace")
        why = _refusal(proc, out)
    return why is None, why or ""


_DIRECTIVE = re.compile(r"^[ \t]*([A-Z][A-Za-z]*)\b", re.M)


def directive_span(text: str, name: str) -> tuple[int, int] | None:
    """Character range of the first directive `name` at the start of a line, up to the next directive."""
    starts = [(m.start(), m.group(1)) for m in _DIRECTIVE.finditer(text)]
    for i, (pos, word) in enumerate(starts):
        if word == name:
            return pos, starts[i + 1][0] if i + 1 < len(starts) else len(text)
    return None


_V3_CROP = re.compile(r'"float\s+cropwindow"\s*\[[^\]]*\]')
_V3_COUNTS = re.compile(r'("integer\s+(?:pixelsamples|xsamples|ysamples)"\s*)(\[\s*[-+\d.eE]+\s*\]|[-+\d.eE]+)')


def _int_param(body: str, name: str, default: int) -> int:
    m = re.search(r'"integer\s+' + name + r'"\s*\[?\s*([-+\d]+)', body)
    return int(m.group(1)) if m else default


def patch_pbrt_v3_for_acceptance(text: str) -> tuple[str, tuple[int, int]]:
    """The main pbrt-v3 file without the Film's crop window and with the sampler's counts set to 1, and the
    film's resolution (pbrt-v3's defaults 1280 x 720, src/core/film.cpp CreateFilm)."""
    res = (1280, 720)
    span = directive_span(text, "Film")
    if span:
        body = text[span[0]:span[1]]
        res = (_int_param(body, "xresolution", 1280), _int_param(body, "yresolution", 720))
        text = text[:span[0]] + _V3_CROP.sub("", body) + text[span[1]:]
    span = directive_span(text, "Sampler")
    if span:
        body = _V3_COUNTS.sub(lambda m: m.group(1) + "[ 1 ]", text[span[0]:span[1]])
        text = text[:span[0]] + body + text[span[1]:]
    return text, res


def stage_main_file(scene: Path, stage: Path, text: str) -> Path:
    """Write `text` as the main file in `stage` beside links to every other entry of the scene's folder, so
    every relative name in it resolves as from the original."""
    for entry in scene.parent.iterdir():
        if entry.name != scene.name:
            os.symlink(entry, stage / entry.name)
    main = stage / scene.name
    main.write_text(text, encoding="utf-8")
    return main


def _accept_pbrt_v3(scene: Path, workdir: Path, exe: str | None, timeout: float) -> tuple[bool, str]:
    text, (xres, yres) = patch_pbrt_v3_for_acceptance(scene.read_text(encoding="utf-8", errors="replace"))
    with tempfile.TemporaryDirectory(prefix="accept-pbrt3-", dir=workdir) as tmp:
        main = stage_main_file(scene, Path(tmp), text)
        out = Path(tmp) / "accept.exr"
        w = PBRT_WINDOW
        crop = [0.0, min(1.0, w / max(xres, 1)), 0.0, min(1.0, w / max(yres, 1))]
        proc = subprocess.run([exe, "--quiet", "--nthreads", "1", "--cropwindow", *(repr(c) for c in crop),
                               "--outfile", str(out), main.name], cwd=tmp,
                              capture_output=True, text=True, timeout=timeout, errors="replace")
        why = _refusal(proc, out)
    return why is None, why or ""


def _accept_in_worker(fmt: str, scene: Path, workdir: Path, timeout: float) -> tuple[bool, str]:
    """Mitsuba 3, LuxCore and LuxRender files are judged in a worker process of their own
    (`verify/worker.py`, mode `accept`)."""
    size = MITSUBA3_SIZE if fmt == "mitsuba-3" else LUXCORE_SIZE
    spec = {"mode": "accept", "renderer": fmt, "scene": str(scene), "width": size[0], "height": size[1]}
    fd, spec_path = tempfile.mkstemp(suffix=".json", dir=workdir)
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        json.dump(spec, f)
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(Path(__file__).resolve().parents[2]), env.get("PYTHONPATH", "")])
    try:
        proc = subprocess.run([sys.executable, "-m", "transpiler.verify.worker", spec_path], capture_output=True,
                              text=True, timeout=timeout, env=env, errors="replace")
    finally:
        os.unlink(spec_path)
    if proc.returncode == 0:
        return True, ""
    lines = [ln for ln in proc.stderr.splitlines() if ln.startswith("worker:")]
    if lines:
        return False, _one_line(lines[0].removeprefix("worker:"))
    code = proc.returncode
    tail = (proc.stderr.strip().splitlines() or [""])[-1]
    what = f"killed by signal {-code}" if code < 0 else f"exit status {code}"
    return False, _one_line(f"{what}{': ' + tail if tail else ''}")
