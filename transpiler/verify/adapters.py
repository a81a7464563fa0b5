"""Renderer adapters behind one interface: which formats a renderer reads, whether it is here, and K renders.

Mitsuba 3 (`mitsuba` package, CPU variant) and LuxCore (`pyluxcore`) render in a worker process
(`verify/worker.py`); pbrt-v4 renders through a `pbrt` executable found on PATH or named by `--pbrt`.
A format no available renderer reads is reported as not verifiable, never faked: Mitsuba 0.6 and
LuxRender 1.x have no renderer here (LuxCore's own .lxs importer is broken on real files, lux.md 9).
"""
from __future__ import annotations

import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from abc import ABC, abstractmethod
from collections.abc import Callable
from pathlib import Path

import numpy as np

from .settings import RenderSettings

#: Longest time one scene's K renders may take in a worker.
RENDER_TIMEOUT_S = 1800


class RenderError(RuntimeError):
    """A renderer refused or failed on a scene; the message is one line."""


class Renderer(ABC):
    """One renderer: `render` returns K linear RGB images (K, H, W, 3) float32, top row first."""

    name: str
    formats: tuple[str, ...]

    @abstractmethod
    def unavailable(self) -> str | None:
        """Why this renderer cannot run here, or None when it can."""

    @abstractmethod
    def render(self, scene: Path, settings: RenderSettings, seeds: list[int], workdir: Path,
               on_render: Callable[[], None] = lambda: None) -> np.ndarray:
        """Render `scene` once per seed with `settings`; call `on_render` after each image."""


class _WorkerRenderer(Renderer):
    """A renderer driven through `python -m transpiler.verify.worker` (one process per scene)."""

    module: str
    variant: str | None = None

    def unavailable(self) -> str | None:
        if importlib.util.find_spec(self.module) is None:
            return f"the {self.module!r} package is not installed (pip install 'transpiler[verify]')"
        return None

    def render(self, scene: Path, settings: RenderSettings, seeds: list[int], workdir: Path,
               on_render: Callable[[], None] = lambda: None) -> np.ndarray:
        workdir.mkdir(parents=True, exist_ok=True)
        fd, out = tempfile.mkstemp(suffix=".npy", dir=workdir)
        os.close(fd)
        spec = {"renderer": self.formats[0], "scene": str(Path(scene).resolve()), "out": out,
                "width": settings.width, "height": settings.height, "spp": settings.spp,
                "integrator": settings.integrator, "max_bounces": settings.max_bounces, "seeds": seeds}
        if self.variant:
            spec["variant"] = self.variant
        spec_path = Path(out).with_suffix(".json")
        spec_path.write_text(json.dumps(spec), encoding="utf-8")
        env = dict(os.environ)
        # the worker imports this package from where it lies, installed or not
        env["PYTHONPATH"] = os.pathsep.join([str(Path(__file__).resolve().parents[2]), env.get("PYTHONPATH", "")])
        # stderr goes to a file, not a pipe, so a chatty renderer cannot block while stdout is read
        with tempfile.TemporaryFile("w+", dir=workdir) as errfile:
            proc = subprocess.Popen([sys.executable, "-m", "transpiler.verify.worker", str(spec_path)],
                                    stdout=subprocess.PIPE, stderr=errfile, text=True, env=env)
            try:
                assert proc.stdout is not None
                with proc.stdout:
                    for line in proc.stdout:
                        if line.startswith("done "):
                            on_render()
                proc.wait(timeout=RENDER_TIMEOUT_S)
            except subprocess.TimeoutExpired:
                proc.kill()
                raise RenderError(f"{self.name} took longer than {RENDER_TIMEOUT_S} s on {scene}") from None
            finally:
                spec_path.unlink(missing_ok=True)
            errfile.seek(0)
            err = errfile.read()
        if proc.returncode != 0:
            lines = [ln for ln in err.splitlines() if ln.startswith("worker:")] or err.strip().splitlines()[-1:]
            os.unlink(out)
            msg = lines[0].removeprefix("worker:").strip() if lines else f"exit status {proc.returncode}"
            raise RenderError(f"{self.name} failed on {scene}: {msg}")
        images = np.load(out)
        os.unlink(out)
        return images


class Mitsuba3(_WorkerRenderer):
    """Mitsuba 3 through the `mitsuba` package, `scalar_rgb` (CPU, RGB like LuxCore)."""

    name = "Mitsuba 3"
    formats = ("mitsuba-3",)
    module = "mitsuba"
    variant = "scalar_rgb"


class LuxCore(_WorkerRenderer):
    """LuxCoreRender 2.x through `pyluxcore`, PATHCPU."""

    name = "LuxCore"
    formats = ("luxcore",)
    module = "pyluxcore"


class PbrtV4(Renderer):
    """pbrt-v4 through its executable: `--spp`, `--seed` and `--outfile` from its command line
    (src/pbrt/cmd/pbrt.cpp); the film size and integrator are set in a patched copy of the main file,
    placed beside links to the scene folder's entries so every relative name still resolves."""

    name = "pbrt-v4"
    formats = ("pbrt-v4",)

    def __init__(self, executable: str | None = None):
        self.executable = executable

    def _exe(self) -> str | None:
        if self.executable:
            return self.executable if Path(self.executable).is_file() or shutil.which(self.executable) else None
        return shutil.which("pbrt")

    def unavailable(self) -> str | None:
        if self._exe() is None:
            return (f"the pbrt executable {self.executable!r} was not found" if self.executable else
                    "no pbrt executable on PATH (name one with --pbrt)")
        return None

    def render(self, scene: Path, settings: RenderSettings, seeds: list[int], workdir: Path,
               on_render: Callable[[], None] = lambda: None) -> np.ndarray:
        from ..images import read_image

        exe = self._exe()
        if exe is None:
            raise RenderError(self.unavailable() or "pbrt is not available")
        scene = Path(scene).resolve()
        workdir.mkdir(parents=True, exist_ok=True)
        stage = Path(tempfile.mkdtemp(prefix="pbrt-", dir=workdir))
        try:
            for entry in scene.parent.iterdir():
                if entry.name != scene.name:
                    os.symlink(entry, stage / entry.name)
            main = stage / scene.name
            main.write_text(patch_pbrt_v4(scene.read_text(encoding="utf-8"), settings), encoding="utf-8")
            images = []
            for seed in seeds:
                out = stage / f"verify-{seed}.exr"
                proc = subprocess.run([exe, "--quiet", "--spp", str(settings.spp), "--seed", str(seed),
                                       "--outfile", str(out), str(main)],
                                      capture_output=True, text=True, timeout=RENDER_TIMEOUT_S)
                if proc.returncode != 0 or not out.is_file():
                    msg = (proc.stderr.strip().splitlines() or [f"exit status {proc.returncode}"])[-1]
                    raise RenderError(f"pbrt failed on {scene}: {msg}")
                images.append(np.asarray(read_image(out).pixels, dtype=np.float32)[..., :3])
                on_render()
            return np.stack(images)
        finally:
            shutil.rmtree(stage, ignore_errors=True)


_DIRECTIVE = re.compile(r"^[ \t]*([A-Z][A-Za-z]*)\b", re.M)
_RES = re.compile(r'"integer\s+([xy]resolution)"\s*(?:\[\s*[-+\d.eE]+\s*\]|[-+\d.eE]+)')
_CROP = re.compile(r'"float\s+cropwindow"\s*\[[^\]]*\]|"integer\s+pixelbounds"\s*\[[^\]]*\]')


def _directive_span(text: str, name: str) -> tuple[int, int] | None:
    """Character range of the first top-level directive `name`, up to the next directive."""
    starts = [(m.start(), m.group(1)) for m in _DIRECTIVE.finditer(text)]
    for i, (pos, word) in enumerate(starts):
        if word == name:
            return pos, starts[i + 1][0] if i + 1 < len(starts) else len(text)
    return None


def patch_pbrt_v4(text: str, s: RenderSettings) -> str:
    """The main pbrt-v4 file with the Film's size set (crop removed), the Integrator replaced and a box
    PixelFilter."""
    from ..converters.depth import bounces_to_pbrt

    depth = bounces_to_pbrt(s.max_bounces)
    depth = getattr(depth, "value", depth)
    integrator = f'Integrator "{s.integrator}" "integer maxdepth" [ {depth} ]\n'
    span = _directive_span(text, "Integrator")
    text = text[:span[0]] + integrator + text[span[1]:] if span else integrator + text
    span = _directive_span(text, "PixelFilter")
    box = 'PixelFilter "box"\n'  # pbrt-v4's box: radius 0.5, one pixel (as on the other side)
    text = text[:span[0]] + box + text[span[1]:] if span else box + text
    span = _directive_span(text, "Film")
    size = f'"integer xresolution" [ {s.width} ] "integer yresolution" [ {s.height} ]'
    if span is None:
        return f'Film "rgb" {size}\n' + text
    body = _CROP.sub("", _RES.sub("", text[span[0]:span[1]]))
    m = re.match(r'\s*Film\s*"[^"]*"', body)
    if m is None:
        raise RenderError("cannot read the Film directive to set the verification size")
    body = body[:m.end()] + " " + size + body[m.end():]
    return text[:span[0]] + body + text[span[1]:]


def renderer_for(fmt: str, *, pbrt: str | None = None) -> Renderer | None:
    """The renderer that reads `fmt`, or None when no renderer reads it at all."""
    table: dict[str, Callable[[], Renderer]] = {"mitsuba-3": Mitsuba3, "luxcore": LuxCore,
                                                "pbrt-v4": lambda: PbrtV4(pbrt)}
    make = table.get(fmt)
    return make() if make else None


def not_verifiable(fmt: str, *, pbrt: str | None = None) -> str | None:
    """Why a scene of `fmt` cannot be rendered here, or None when it can."""
    r = renderer_for(fmt, pbrt=pbrt)
    if r is None:
        return f"no renderer available here reads {fmt} (give --reference with a version in another format)"
    return r.unavailable()
