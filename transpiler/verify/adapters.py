"""Renderer adapters behind one interface: which formats a renderer reads, whether it is here, and K renders.

Mitsuba 3 (`mitsuba` package, CPU variant) and LuxCore (`pyluxcore`) render in a worker process
(`verify/worker.py`); pbrt-v4 and pbrt-v3 render through their executables, `pbrt` and `pbrt3` on PATH or
named by `--pbrt` / `--pbrt3`, Tungsten through `tungsten` on PATH. A format no available renderer reads is reported as not verifiable, never
faked: Mitsuba 0.6 and LuxRender 1.x have no renderer here (LuxCore's own .lxs importer, `ParseLXS`, misreads
ordinary LuxRender files: verify/accept.py).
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
    #: True when the renderer transports spectra (RGB inputs upsampled, the image projected back), False when
    #: it multiplies RGB triples; the two differ by design on coloured light meeting coloured surfaces.
    spectral: bool = False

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
    """Mitsuba 3 through the `mitsuba` package: `scalar_rgb` (CPU, RGB like LuxCore and pbrt-v3), or
    `scalar_spectral` when asked (`spectral=True`): it upsamples sRGB inputs with Jakob & Hanika's sigmoid
    spectra (2019) as pbrt-v4 does, emitters times the colour space's D65 illuminant."""

    name = "Mitsuba 3"
    formats = ("mitsuba-3",)
    module = "mitsuba"
    variant = "scalar_rgb"

    def __init__(self, spectral: bool = False):
        self.spectral = spectral
        self.variant = "scalar_spectral" if spectral else "scalar_rgb"
        if spectral:
            self.name = "Mitsuba 3 (spectral)"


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
    spectral = True  # pbrt-v4 renders spectrally only (src/pbrt/util/spectrum.h SampledSpectrum)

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


class PbrtV3(Renderer):
    """pbrt-v3 through its executable (`pbrt3` on PATH or named by `--pbrt3`). pbrt-v3 has no `--spp` and no
    seed: its samplers draw from a stream per 16 x 16 tile, seeded by the tile's index
    (src/core/integrator.cpp SamplerIntegrator::Render, Sampler::Clone). So render k is made on a film k
    pixels wider whose screen window extends to the left by k pixels (`screenwindow`, cameras/perspective.cpp
    and orthographic.cpp), which moves every pixel of the image to another place in the tile grid, hence
    to other random numbers, and the image is its last W columns. Sample count, film size, integrator and
    a box pixel filter are set in a patched copy of the main file, as for pbrt-v4."""

    name = "pbrt-v3"
    formats = ("pbrt-v3",)

    def __init__(self, executable: str | None = None):
        self.executable = executable

    def _exe(self) -> str | None:
        if self.executable:
            return self.executable if Path(self.executable).is_file() or shutil.which(self.executable) else None
        return shutil.which("pbrt3")

    def unavailable(self) -> str | None:
        if self._exe() is None:
            return (f"the pbrt-v3 executable {self.executable!r} was not found" if self.executable else
                    "no pbrt3 executable on PATH (name one with --pbrt3)")
        return None

    def render(self, scene: Path, settings: RenderSettings, seeds: list[int], workdir: Path,
               on_render: Callable[[], None] = lambda: None) -> np.ndarray:
        from ..images import read_image
        from .accept import stage_main_file

        exe = self._exe()
        if exe is None:
            raise RenderError(self.unavailable() or "pbrt3 is not available")
        scene = Path(scene).resolve()
        text = scene.read_text(encoding="utf-8")
        workdir.mkdir(parents=True, exist_ok=True)
        images = []
        for k, seed in enumerate(seeds):
            stage = Path(tempfile.mkdtemp(prefix="pbrt3-", dir=workdir)).resolve()
            try:
                main = stage_main_file(scene, stage, patch_pbrt_v3(text, settings, shift=seed))
                out = stage / f"verify-{seed}.pfm"
                proc = subprocess.run([exe, "--quiet", "--outfile", str(out), main.name], cwd=stage,
                                      capture_output=True, text=True, timeout=RENDER_TIMEOUT_S, errors="replace")
                errors = [ln for ln in proc.stderr.splitlines() if "Error:" in ln]
                if proc.returncode != 0 or errors or not out.is_file():
                    msg = (errors or proc.stderr.strip().splitlines() or [f"exit status {proc.returncode}"])[-1]
                    raise RenderError(f"pbrt3 failed on {scene}: {msg}")
                img = np.asarray(read_image(out).pixels, dtype=np.float32)[..., :3]
                images.append(img[:, img.shape[1] - settings.width:])
                on_render()
            finally:
                shutil.rmtree(stage, ignore_errors=True)
        return np.stack(images)


class Tungsten(Renderer):
    """Tungsten through its executable (`tungsten` on PATH): `--spp`, `--seed`, `--threads`, `--output-directory`
    and `--hdr-output-file` from its command line (tunabrain/tungsten src/standalone/main.cpp, its --help); the
    resolution, a box reconstruction filter, the path tracer's bounces and fixed (non-adaptive) sampling are set in
    a patched copy of the JSON scene (`patch_tungsten`), placed beside links to the scene folder's entries so every
    relative name still resolves. The image lands as the PFM named by --hdr-output-file in the output directory."""

    name = "tungsten"
    formats = ("tungsten",)

    def __init__(self, executable: str | None = None):
        self.executable = executable

    def _exe(self) -> str | None:
        if self.executable:
            return self.executable if Path(self.executable).is_file() or shutil.which(self.executable) else None
        return shutil.which("tungsten")

    def unavailable(self) -> str | None:
        if self._exe() is None:
            return (f"the tungsten executable {self.executable!r} was not found" if self.executable else
                    "no tungsten executable on PATH")
        return None

    def render(self, scene: Path, settings: RenderSettings, seeds: list[int], workdir: Path,
               on_render: Callable[[], None] = lambda: None) -> np.ndarray:
        from ..images import read_image

        exe = self._exe()
        if exe is None:
            raise RenderError(self.unavailable() or "tungsten is not available")
        scene = Path(scene).resolve()
        workdir.mkdir(parents=True, exist_ok=True)
        stage = Path(tempfile.mkdtemp(prefix="tungsten-", dir=workdir)).resolve()
        try:
            for entry in scene.parent.iterdir():
                if entry.name != scene.name:
                    os.symlink(entry, stage / entry.name)
            main = stage / scene.name
            main.write_text(patch_tungsten(scene.read_text(encoding="utf-8"), settings), encoding="utf-8")
            images = []
            for seed in seeds:
                out = f"verify-{seed}.pfm"
                for _attempt in range(2):
                    proc = subprocess.run([exe, "--threads", str(max(1, (os.cpu_count() or 2))), "--restart",
                                           "--spp", str(settings.spp), "--seed", str(seed), "--output-directory",
                                           str(stage), "--hdr-output-file", out, str(main)],
                                          capture_output=True, text=True, timeout=RENDER_TIMEOUT_S, cwd=stage)
                    # Tungsten's thread pool now and then aborts at exit ("pthread_mutex_destroy failed", a mutex
                    # destroyed while held): the same seed is rendered once more, which gives the same image.
                    if proc.returncode == 0 or "pthread_mutex_destroy" not in proc.stderr:
                        break
                if proc.returncode != 0 or not (stage / out).is_file():
                    lines = (proc.stderr.strip() or proc.stdout.strip()).splitlines()
                    raise RenderError(f"tungsten failed on {scene}: {(lines or [f'exit status {proc.returncode}'])[-1]}")
                images.append(np.asarray(read_image(stage / out).pixels, dtype=np.float32)[..., :3])
                on_render()
            return np.stack(images)
        finally:
            shutil.rmtree(stage, ignore_errors=True)


def patch_tungsten(text: str, s: RenderSettings) -> str:
    """The JSON scene with the camera's resolution set, a box reconstruction filter (one pixel, as on the other
    side), the path tracer with `s.max_bounces` scattering events and non-adaptive sampling."""
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise RenderError(f"the Tungsten scene is not JSON: {exc.msg} at line {exc.lineno}") from None
    camera = doc.get("camera")
    if not isinstance(camera, dict):
        raise RenderError("Tungsten verification needs a camera to place the renders")
    camera["resolution"] = [s.width, s.height]
    camera["reconstruction_filter"] = "box"
    integrator = doc.get("integrator") if isinstance(doc.get("integrator"), dict) else {}
    # max_bounces counts path segments, one more than the scattering events (TraceBase::handleSurface)
    doc["integrator"] = {**integrator, "type": "path_tracer", "max_bounces": int(s.max_bounces) + 1}
    renderer = doc.get("renderer") if isinstance(doc.get("renderer"), dict) else {}
    doc["renderer"] = {**renderer, "spp": s.spp, "adaptive_sampling": False, "enable_resume_render": False,
                       "overwrite_output_files": True, "output_file": "verify.png"}
    return json.dumps(doc, indent=1)


_DIRECTIVE = re.compile(r"^[ \t]*([A-Z][A-Za-z]*)\b", re.M)
_RES = re.compile(r'"integer\s+([xy]resolution)"\s*(?:\[\s*[-+\d.eE]+\s*\]|[-+\d.eE]+)')
_SEED = re.compile(r'"integer\s+seed"\s*(?:\[\s*[-+\d]+\s*\]|[-+\d]+)')
_CROP = re.compile(r'"float\s+cropwindow"\s*\[[^\]]*\]|"integer\s+pixelbounds"\s*\[[^\]]*\]')


def _directive_span(text: str, name: str) -> tuple[int, int] | None:
    """Character range of the first top-level directive `name`, up to the next directive."""
    starts = [(m.start(), m.group(1)) for m in _DIRECTIVE.finditer(text)]
    for i, (pos, word) in enumerate(starts):
        if word == name:
            return pos, starts[i + 1][0] if i + 1 < len(starts) else len(text)
    return None


def patch_pbrt_v4(text: str, s: RenderSettings) -> str:
    """The main pbrt-v4 file with the Film's size set (crop removed), the Integrator replaced, a box PixelFilter and
    the Sampler's own seed removed, so that `--seed` varies the renders."""
    from ..converters.common.depth import bounces_to_pbrt

    depth = bounces_to_pbrt(s.max_bounces)
    depth = getattr(depth, "value", depth)
    integrator = f'Integrator "{s.integrator}" "integer maxdepth" [ {depth} ]\n'
    span = _directive_span(text, "Integrator")
    text = text[:span[0]] + integrator + text[span[1]:] if span else integrator + text
    span = _directive_span(text, "PixelFilter")
    box = 'PixelFilter "box"\n'  # pbrt-v4's box: radius 0.5, one pixel (as on the other side)
    text = text[:span[0]] + box + text[span[1]:] if span else box + text
    span = _directive_span(text, "Sampler")
    if span is not None:  # a sampler's own seed wins over --seed (src/pbrt/samplers.cpp: GetOneInt("seed", Options->seed))
        text = text[:span[0]] + _SEED.sub("", text[span[0]:span[1]]) + text[span[1]:]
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


_FLOATS = r"\[([^\]]*)\]"


def _floats_param(body: str, name: str) -> list[float] | None:
    m = re.search(r'"float\s+' + name + r'"\s*' + _FLOATS, body)
    if m is None:
        m2 = re.search(r'"float\s+' + name + r'"\s*([-+\d.eE]+)', body)
        return [float(m2.group(1))] if m2 else None
    return [float(x) for x in m.group(1).split()]


def patch_pbrt_v3(text: str, s: RenderSettings, shift: int = 0) -> str:
    """The main pbrt-v3 file for render `shift` of a verification: film `s.width + shift` x `s.height` without
    crop window, the camera's screen window widened to the left by `shift` pixels (the file's own window or
    pbrt-v3's default from the file's aspect ratio, cameras/perspective.cpp CreatePerspectiveCamera), the
    Integrator, a random Sampler with `s.spp` samples and a box PixelFilter of one pixel."""
    from ..converters.common.depth import bounces_to_pbrt

    depth = bounces_to_pbrt(s.max_bounces)
    depth = getattr(depth, "value", depth)
    film = _directive_span(text, "Film")
    film_body = text[film[0]:film[1]] if film else ""
    xres = int(m.group(1)) if (m := re.search(r'"integer\s+xresolution"\s*\[?\s*(\d+)', film_body)) else 1280
    yres = int(m.group(1)) if (m := re.search(r'"integer\s+yresolution"\s*\[?\s*(\d+)', film_body)) else 720
    cam = _directive_span(text, "Camera")
    if cam is None:
        raise RenderError("pbrt-v3 verification needs a Camera directive to place the renders")
    cam_body = text[cam[0]:cam[1]]
    kind = re.match(r'\s*Camera\s*"([^"]*)"', cam_body)
    if kind is None or kind.group(1) not in ("perspective", "orthographic"):
        raise RenderError("pbrt-v3 verification varies its renders through the screen window of a perspective or "
                          "orthographic camera only")
    window = _floats_param(cam_body, "screenwindow")
    if window is None or len(window) != 4:
        frame = (_floats_param(cam_body, "frameaspectratio") or [xres / yres])[0]
        window = [-frame, frame, -1.0, 1.0] if frame > 1 else [-1.0, 1.0, -1.0 / frame, 1.0 / frame]
    window[0] -= shift * (window[1] - window[0]) / s.width
    cam_body = re.sub(r'"float\s+screenwindow"\s*' + _FLOATS, "", cam_body).rstrip()
    cam_body += ' "float screenwindow" [ ' + " ".join(repr(float(w)) for w in window) + " ]\n"
    text = text[:cam[0]] + cam_body + text[cam[1]:]
    directives = {
        "Integrator": f'Integrator "{s.integrator}" "integer maxdepth" [ {depth} ]\n',
        "Sampler": f'Sampler "random" "integer pixelsamples" [ {s.spp} ]\n',
        "PixelFilter": 'PixelFilter "box"\n',  # pbrt-v3's box: radius 0.5, one pixel
    }
    for name, line in directives.items():
        span = _directive_span(text, name)
        text = text[:span[0]] + line + text[span[1]:] if span else line + text
    span = _directive_span(text, "Film")
    size = f'"integer xresolution" [ {s.width + shift} ] "integer yresolution" [ {s.height} ]'
    if span is None:
        return f'Film "image" {size}\n' + text
    body = _CROP.sub("", _RES.sub("", text[span[0]:span[1]]))
    m = re.match(r'\s*Film\s*"[^"]*"', body)
    if m is None:
        raise RenderError("cannot read the Film directive to set the verification size")
    body = body[:m.end()] + " " + size + body[m.end():]
    return text[:span[0]] + body + text[span[1]:]


def renderer_for(fmt: str, *, pbrt: str | None = None, pbrt3: str | None = None,
                 spectral: bool = False) -> Renderer | None:
    """The renderer that reads `fmt`, or None when no renderer reads it at all; `spectral` picks Mitsuba 3's
    spectral variant (verify renders it in RGB: verify/run.py)."""
    table: dict[str, Callable[[], Renderer]] = {"mitsuba-3": lambda: Mitsuba3(spectral), "luxcore": LuxCore,
                                                "pbrt-v4": lambda: PbrtV4(pbrt), "pbrt-v3": lambda: PbrtV3(pbrt3),
                                                "tungsten": Tungsten}
    make = table.get(fmt)
    return make() if make else None


def not_verifiable(fmt: str, *, pbrt: str | None = None, pbrt3: str | None = None) -> str | None:
    """Why a scene of `fmt` cannot be rendered here, or None when it can."""
    r = renderer_for(fmt, pbrt=pbrt, pbrt3=pbrt3)
    if r is None:
        return f"no renderer available here reads {fmt} (give --reference with a version in another format)"
    return r.unavailable()
