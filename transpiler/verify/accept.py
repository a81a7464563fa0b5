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
    workdir = Path(workdir).resolve()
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
        elif fmt == "luxrender":
            ok, msg = _accept_luxrender(scene, workdir, timeout)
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


def stage_files(folder: Path, stage: Path, texts: dict[str, str]) -> None:
    """Mirror `folder` in `stage` with links to its entries, except that the files named in `texts` (paths
    relative to `folder`) are written there with the given text: every folder on their way is a real folder
    whose other entries are links, so nothing is ever written through a link into the original."""
    stage = stage.resolve()
    rels = [Path(r) for r in texts]
    if any(r.is_absolute() or ".." in r.parts for r in rels):
        raise ValueError("a staged file must lie inside the scene's folder")
    dirs = {Path(*r.parts[:k]) for r in rels for k in range(len(r.parts))}  # includes Path(".")

    def fill(rel: Path) -> None:
        (stage / rel).mkdir(parents=True, exist_ok=True)
        for entry in (folder / rel).iterdir():
            sub = rel / entry.name
            if sub in dirs and entry.is_dir():
                fill(sub)
            elif sub not in rels:
                os.symlink(entry.resolve(), stage / sub)

    fill(Path("."))
    for rel, text in texts.items():
        target = stage / rel
        if target.is_symlink() or not target.parent.resolve().is_relative_to(stage):
            raise ValueError(f"refusing to write {rel} through a link")
        target.write_text(text, encoding="utf-8")


def stage_main_file(scene: Path, stage: Path, text: str) -> Path:
    """Write `text` as the main file in `stage` beside links to every other entry of the scene's folder, so
    every relative name in it resolves as from the original."""
    stage_files(scene.parent, stage, {scene.name: text})
    return stage / scene.name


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


#: pyluxcore 2.11's ParseLXS loses the graphics state across AttributeBegin/AttributeEnd: after a
#: `NamedMaterial`, the next shape in a later attribute block fails with this message (a minimal file that
#: shows it: tests/verify/test_acceptance.py PARSELXS_NAMED_MATERIAL_BUG). LuxRender 1.x reads such files.
PARSELXS_GRAPHICS_STATE_BUG = "Undefined property in Properties::Get(): type"
#: The only shapes ParseLXS reads (src/luxcore/luxparser/luxparse.y, SHAPE): it logs any other as ignored and
#: then fails on the object without a shape ("Missing shape in object definition"); LuxRender 1.x reads them.
PARSELXS_SHAPES = ("trianglemesh", "mesh", "plymesh")
#: ParseLXS passes LuxRender 1.x's Preetham `sky` (and `sunsky`'s sky) to LuxCore as `sky`, a type LuxCore 2.x
#: no longer has ("Unknown light type: sky"); LuxCore's sky2 stands in for it in the judged copy.
PARSELXS_LIGHTS = {"sky": "sky2", "sunsky": "sunsky2"}
#: ParseLXS gives LuxRender's 2D `dots` texture a 3D mapping (luxparse.y, Texture "dots":
#: GetTextureMapping3D), which LuxCore's dots refuses ("Unknown 2D texture coordinate mapping type:
#: uvmapping3d"); a constant stands in for it in the judged copy.
PARSELXS_REPLACED = {**PARSELXS_LIGHTS, "dots": "constant"}
#: ParseLXS loses a named volume's properties once the graphics state is copied (an attribute block, another
#: volume defined): the next shape using it fails with this message. No rewrite of the file avoids it, so such
#: a refusal is ParseLXS's, shown on a minimal file in tests/verify/test_accept_judges.py PARSELXS_VOLUME_BUG.
PARSELXS_VOLUME_BUG = "Undefined property in Properties::Get(): sigma_a"


def _accept_luxrender(scene: Path, workdir: Path, timeout: float) -> tuple[bool, str]:
    """ParseLXS on the file as it is; where only ParseLXS's graphics-state bug stops it, again on a copy in
    which every `NamedMaterial "x"` is the equivalent `Material` with x's parameters (in LuxRender 1.x both
    set the graphics state's material to one MakeMaterial made from those parameters: LuxRender/Lux
    core/context.cpp Context::MakeNamedMaterial, NamedMaterial, Material), so that everything else in the
    file is still judged by LuxCore's importer."""
    ok, msg = _accept_in_worker("luxrender", scene, workdir, timeout)
    if ok:
        return ok, msg
    with tempfile.TemporaryDirectory(prefix="accept-lxs-", dir=workdir) as tmp:
        main, inlined, removed = _stage_for_parselxs(scene, Path(tmp))
        if not inlined and not removed:
            return ok, msg
        ok2, msg2 = _accept_in_worker("luxrender", main, workdir, timeout)
    if not ok2:
        return False, msg2
    msg2 = f"; {msg2}" if msg2 else ""
    done = [f"{inlined} NamedMaterial inlined"] if inlined else []
    done += [f"{n} {kind} replaced" if "->" in kind else f"{n} {kind} shape{'s' if n > 1 else ''} removed"
             for kind, n in sorted(removed.items())]
    return True, "ParseLXS accepted it with " + ", ".join(done) + " (ParseLXS's own limits: verify/accept.py)" + msg2


_INCLUDE = re.compile(r'^[ \t]*Include\s+"([^"]+)"', re.M)
_STRING_TYPE = re.compile(r'"string\s+type"\s*\[?\s*"([^"]*)"')


def _luxrender_directives(text: str, file: str) -> list[tuple[str, int, int, list]]:
    """(name, start, end, tokens) of every directive in LuxRender text: a capitalised bare word outside
    brackets starts one, which runs up to the next."""
    from ..readers.pbrt_tokens import LBRACKET, RBRACKET, WORD, Lexer

    lexer = Lexer(text, file)
    found: list[tuple[str, int, list]] = []
    depth = 0
    while (tok := lexer.next()) is not None:
        if tok.kind == LBRACKET:
            depth += 1
        elif tok.kind == RBRACKET:
            depth -= 1
        elif depth == 0 and tok.kind == WORD and tok.value[:1].isupper():
            found.append((tok.value, tok.pos, []))
            continue
        if found:
            found[-1][2].append(tok)
    return [(name, start, found[i + 1][1] if i + 1 < len(found) else len(text), toks)
            for i, (name, start, toks) in enumerate(found)]


def _string_end(text: str, pos: int) -> int:
    """The offset just after the quoted string that opens at `pos` (a backslash escapes the next character)."""
    i = pos + 1
    while i < len(text) and text[i] != '"':
        i += 2 if text[i] == "\\" else 1
    return i + 1


def _stage_for_parselxs(scene: Path, stage: Path) -> tuple[Path, int, dict[str, int]]:
    """A copy of the .lxs and the files it includes with named materials inlined, the shapes ParseLXS cannot
    read removed and its unknown sky lights replaced, beside links to the rest of the scene's folder; with the
    count of inlined materials and of each removed shape or replaced light kind."""
    from ..readers.pbrt_tokens import STRING

    texts: dict[str, str] = {scene.name: scene.read_text(encoding="utf-8", errors="replace")}
    for name in _INCLUDE.findall(texts[scene.name]):
        if (scene.parent / name).is_file():
            texts[name] = (scene.parent / name).read_text(encoding="utf-8", errors="replace")
    directives = {name: _luxrender_directives(text, name) for name, text in texts.items()}
    materials: dict[str, str] = {}
    for name, items in directives.items():
        for word, start, end, toks in items:
            if word == "MakeNamedMaterial" and toks and toks[0].kind == STRING:
                materials[toks[0].value] = texts[name][_string_end(texts[name], toks[0].pos):end]
    inlined, removed, replaced = 0, {}, {}
    for name, items in directives.items():
        text, out, last = texts[name], [], 0
        for word, start, end, toks in items:
            if word == "NamedMaterial" and toks and toks[0].kind == STRING and toks[0].value in materials:
                params = materials[toks[0].value]
                m = _STRING_TYPE.search(params)
                out += [text[last:start], f'Material "{m.group(1) if m else "matte"}"', params.rstrip(), "\n"]
                last, inlined = end, inlined + 1
            elif word == "Shape" and toks and toks[0].kind == STRING and toks[0].value not in PARSELXS_SHAPES:
                out.append(text[last:start])
                last = end
                removed[toks[0].value] = removed.get(toks[0].value, 0) + 1
            elif word == "Texture" and len(toks) > 2 and toks[2].kind == STRING and toks[2].value == "dots":
                out += [text[last:toks[2].pos], '"constant"']
                last = toks[2].pos + len("dots") + 2
                replaced["dots"] = replaced.get("dots", 0) + 1
            elif word == "LightSource" and toks and toks[0].kind == STRING and toks[0].value in PARSELXS_LIGHTS:
                out += [text[last:toks[0].pos], f'"{PARSELXS_LIGHTS[toks[0].value]}"']
                last = toks[0].pos + len(toks[0].value) + 2
                replaced[toks[0].value] = replaced.get(toks[0].value, 0) + 1
        texts[name] = "".join(out) + text[last:]
    stage_files(scene.parent, stage, texts)
    kinds = {**removed, **{f"{k}->{PARSELXS_REPLACED[k]}": n for k, n in replaced.items()}}
    return stage / scene.name, inlined, kinds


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
        return True, "; ".join(ln.removeprefix("note:").strip() for ln in proc.stdout.splitlines()
                               if ln.startswith("note:"))
    lines = [ln for ln in proc.stderr.splitlines() if ln.startswith("worker:")]
    if lines:
        return False, _one_line(lines[0].removeprefix("worker:"))
    code = proc.returncode
    tail = (proc.stderr.strip().splitlines() or [""])[-1]
    what = f"killed by signal {-code}" if code < 0 else f"exit status {code}"
    return False, _one_line(f"{what}{': ' + tail if tail else ''}")
