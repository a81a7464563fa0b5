"""Render one scene K times (one per seed) with Mitsuba 3 or LuxCore, in a process of its own.

Run as `python -m transpiler.verify.worker SPEC.json`; SPEC names the renderer, the scene, the settings, the
seeds and the .npy file that receives the (K, H, W, 3) float32 linear RGB images, top row first. Each render
runs in a child process because pyluxcore 2.11 aborts the interpreter at exit when mitsuba was imported
first (and, in 2.11.2, after any render) and because it lets `verify --jobs` render scenes side by side. The worker prints
`done <seed>` after each render so the parent can move its progress bar; an error is one line on stderr
beginning with `worker:` and exit status 1.
"""
from __future__ import annotations

import json
import os
import re
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

#: Longest time one LuxCore render may take before it is stopped (halt conditions are only checked
#: when the session's stats are updated, RenderSession::UpdateStats, so the loop below checks both).
LUXCORE_TIMEOUT_S = 600.0


def _rgb(a: np.ndarray) -> np.ndarray:
    """A film's pixels as H x W x 3: luminance films are repeated, alpha and extra channels dropped."""
    a = np.asarray(a, dtype=np.float32)
    if a.ndim == 2:
        a = a[:, :, None]
    if a.shape[2] == 1:
        return np.repeat(a, 3, axis=2)
    if a.shape[2] == 2:  # luminance + alpha
        return np.repeat(a[:, :, :1], 3, axis=2)
    return a[:, :, :3]


def _load_mitsuba3_with_box_filter(mi: Any, path: str) -> Any:
    """The scene with every film's pixel filter replaced by a one-pixel box (as on the other side of the
    verification) and without its integrators, from a patched copy in a temporary folder; the file's own folder stays first on the file
    resolver, so every name in it resolves as before. A film in an included file keeps its filter."""
    import tempfile

    from lxml import etree

    src = Path(path).resolve()
    parser = etree.XMLParser(resolve_entities=False, no_network=True, remove_blank_text=False)
    tree = etree.parse(str(src), parser)
    for film in tree.iter("film"):
        for old in film.findall("rfilter"):
            film.remove(old)
        etree.SubElement(film, "rfilter", type="box")
    # The scene's integrators are replaced at render time; some load only in other variants (`stokes` needs
    # a polarized one, `direct_projective` an AD one), so they are taken out before loading.
    root = tree.getroot()
    for integrator in root.findall("integrator"):
        root.remove(integrator)
    mi.Thread.thread().file_resolver().prepend(str(src.parent))
    with tempfile.TemporaryDirectory(prefix="verify-m3-") as tmp:
        patched = Path(tmp) / src.name
        tree.write(str(patched), xml_declaration=True, encoding="utf-8")
        return mi.load_file(str(patched))


def render_mitsuba3(spec: dict[str, Any]) -> list[np.ndarray]:
    """Load the file as it is but for a box pixel filter; only the film size, integrator, sample count and
    seed are overridden besides."""
    import mitsuba as mi

    from ..converters.common.depth import bounces_to_mitsuba

    mi.set_variant(spec.get("variant", "scalar_rgb"))
    scene = _load_mitsuba3_with_box_filter(mi, spec["scene"])
    sensor = scene.sensors()[0]
    params = mi.traverse(sensor)
    # Film.traverse exposes `size`; setting it alone resets the crop window to the whole film and the
    # camera recomputes its projection (mitsuba3 src/render/film.cpp, parameters_changed).
    params["film.size"] = [spec["width"], spec["height"]]
    params.update()
    integrator = mi.load_dict({"type": spec["integrator"], "max_depth": bounces_to_mitsuba(spec["max_bounces"])})
    out = []
    for seed in spec["seeds"]:
        img = mi.render(scene, sensor=sensor, integrator=integrator, spp=spec["spp"], seed=seed)
        out.append(_rgb(np.asarray(img)))
        print(f"done {seed}", flush=True)
    return out


def render_luxcore(spec: dict[str, Any]) -> list[np.ndarray]:
    """Load the .cfg as it is; override film size, engine, depth, sample count and seed; write no files."""
    import pyluxcore

    from ..converters.luxcore.values import bounces_to_depth, bounces_to_lobe_depth
    from ..converters import Approx

    cfg = os.path.abspath(spec["scene"])
    pyluxcore.Init(lambda msg: None)
    props = pyluxcore.Properties(cfg)
    # LuxCore resolves relative names from the working directory: the folder from which the cfg's
    # scene.file is found, the cfg's own or an ancestor (LuxCore's own scenes name paths from the
    # repository root), as the reader finds it (readers/luxcore.py _find_scene_file).
    scene_file = props.Get("scene.file").GetString()
    here = Path(cfg).parent
    os.chdir(next((b for b in [here, *list(here.parents)[:4]] if (b / scene_file).is_file()), here))
    for prefix in ("film.outputs", "periodicsave", "batch.halt", "film.noiseestimation"):
        for name in props.GetAllNames(prefix):
            props.Delete(name)
    w, h = spec["width"], spec["height"]
    full_w = props.Get("film.width", [640]).GetInt()  # LuxCore's film defaults (slg/film/film.cpp)
    full_h = props.Get("film.height", [480]).GetInt()
    total = bounces_to_depth(spec["max_bounces"])
    total = total.value if isinstance(total, Approx) else total
    lobe = bounces_to_lobe_depth(spec["max_bounces"])
    overrides = {"film.width": w, "film.height": h, "batch.haltspp": spec["spp"],
                 "renderengine.type": "PATHCPU", "sampler.type": "RANDOM",
                 # a one-pixel box, as on the other side: LuxCore importance-samples its filter across the
                 # frame's edge where Mitsuba 3 splats inside it, so wider filters differ at every edge
                 "film.filter.type": "BOX", "film.filter.width": 0.5,
                 "film.filter.xwidth": 0.5, "film.filter.ywidth": 0.5,
                 "path.pathdepth.total": total, "path.pathdepth.diffuse": lobe,
                 "path.pathdepth.glossy": lobe, "path.pathdepth.specular": lobe}
    for k, v in overrides.items():
        props.Set(pyluxcore.Property(k, v))
    scene_props = pyluxcore.Properties(props.Get("scene.file").GetString())
    scene_props.Set(pyluxcore.Property("scene.camera.screenwindow",
                                       _screenwindow_at(scene_props, full_w, full_h, h)))
    out = []
    for seed in spec["seeds"]:
        props.Set(pyluxcore.Property("renderengine.seed", int(seed) + 1))  # LuxCore seeds start at 1
        scene = pyluxcore.Scene()
        scene.Parse(scene_props)
        config = pyluxcore.RenderConfig(props, scene)
        session = pyluxcore.RenderSession(config)
        session.Start()
        t0 = time.time()
        while not session.HasDone():
            time.sleep(0.01)
            session.UpdateStats()
            if time.time() - t0 > LUXCORE_TIMEOUT_S:
                raise RuntimeError(f"LuxCore did not reach {spec['spp']} spp in {LUXCORE_TIMEOUT_S:.0f} s")
        session.Stop()
        buf = np.zeros(w * h * 3, dtype=np.float32)
        # GetOutputFloat(RGB) is the linear radiance before the image pipeline, bottom row first (as measured with pyluxcore 2.11.2: tests/support/luxcore_render.py flips it too)
        session.GetFilm().GetOutputFloat(pyluxcore.FilmOutputType.RGB, buf)
        out.append(buf.reshape(h, w, 3)[::-1].copy())
        print(f"done {seed}", flush=True)
    return out


def _screenwindow_at(scene_props: Any, full_w: int, full_h: int, h: int) -> list[float]:
    """The screen window that makes LuxCore's image at height `h` frame the scene as at the file's height.

    LuxCore's perspective raster is one pixel off in y at any resolution (measured; the LuxCore writer
    corrects it for the film's own size: converters/luxcore/values.py screenwindow), so a file rendered smaller
    would move by one small pixel minus one full-size pixel. The window's y bounds move by that
    difference; without a window in the file, LuxCore's default is used (slg/cameras/projective.cpp).
    """
    if scene_props.IsDefined("scene.camera.screenwindow"):
        sw = [float(x) for x in scene_props.Get("scene.camera.screenwindow").GetFloats()]
    else:
        frame = full_w / full_h
        sw = [-frame, frame, -1.0, 1.0] if frame < 1 else [-1.0, 1.0, -1.0 / frame, 1.0 / frame]
    dy = (sw[3] - sw[2]) * (1.0 / h - 1.0 / full_h)
    return [sw[0], sw[1], sw[2] - dy, sw[3] - dy]


RENDERERS = {"mitsuba-3": render_mitsuba3, "luxcore": render_luxcore}

#: Mitsuba 3 plugins that load only in a polarized variant (mitsuba3 src/bsdfs/polarizer.cpp, retarder.cpp,
#: pplastic.cpp, measured_polarized.cpp; src/integrators/stokes.cpp).
_POLARIZED = re.compile(r'type\s*=\s*"(?:stokes|polarizer|retarder|pplastic|measured_polarized)"')


def accept_mitsuba3(spec: dict[str, Any]) -> None:
    """Load the file as it is (a polarized variant when it uses polarized plugins, `scalar_rgb` otherwise) and
    render one sample per pixel at the spec's size with the scene's own integrator."""
    import mitsuba as mi

    path = Path(spec["scene"]).resolve()
    text = path.read_text(encoding="utf-8", errors="replace")
    mi.set_variant("scalar_spectral_polarized" if _POLARIZED.search(text) else "scalar_rgb")
    mi.Thread.thread().file_resolver().prepend(str(path.parent))
    scene = mi.load_file(str(path))
    if not scene.sensors():  # a scene without a camera loads but has nothing to render
        return
    sensor = scene.sensors()[0]
    params = mi.traverse(sensor)
    if "film.size" in params:
        params["film.size"] = [spec["width"], spec["height"]]
        params.update()
    img = np.asarray(mi.render(scene, sensor=sensor, spp=1))
    if not np.all(np.isfinite(img)):
        raise RuntimeError("the render has non-finite pixels")


def _luxcore_session(pyluxcore: Any, props: Any, scene: Any | None, spec: dict[str, Any]) -> None:
    """One pass of a LuxCore render of `props` (and `scene`, when already parsed) at the spec's size."""
    for prefix in ("film.outputs", "periodicsave", "batch.halt", "film.noiseestimation"):
        for name in props.GetAllNames(prefix):
            props.Delete(name)
    props.Set(pyluxcore.Property("film.width", spec["width"]))
    props.Set(pyluxcore.Property("film.height", spec["height"]))
    props.Set(pyluxcore.Property("batch.haltspp", 1))
    engine = props.Get("renderengine.type", ["PATHCPU"]).GetString()
    if "OCL" in engine or engine.startswith("RT"):  # no OpenCL device here; RT engines never halt
        props.Set(pyluxcore.Property("renderengine.type", "PATHCPU"))
    config = pyluxcore.RenderConfig(props) if scene is None else pyluxcore.RenderConfig(props, scene)
    session = pyluxcore.RenderSession(config)
    session.Start()
    t0 = time.time()
    while not session.HasDone():
        time.sleep(0.01)
        session.UpdateStats()
        if time.time() - t0 > LUXCORE_TIMEOUT_S:
            raise RuntimeError(f"LuxCore did not finish one pass in {LUXCORE_TIMEOUT_S:.0f} s")
    session.Stop()


def accept_luxcore(spec: dict[str, Any]) -> None:
    """Parse the .cfg and its scene as they are (LuxCore's RenderConfig) and render one pass."""
    import pyluxcore

    cfg = os.path.abspath(spec["scene"])
    pyluxcore.Init(lambda msg: None)
    props = pyluxcore.Properties(cfg)
    scene_file = props.Get("scene.file").GetString()
    here = Path(cfg).parent
    os.chdir(next((b for b in [here, *list(here.parents)[:4]] if (b / scene_file).is_file()), here))
    _luxcore_session(pyluxcore, props, None, spec)


def accept_luxrender(spec: dict[str, Any]) -> None:
    """Read the .lxs with LuxCore's own LuxRender importer (`pyluxcore.ParseLXS`) and render one pass of
    what it gives."""
    import pyluxcore

    lxs = os.path.abspath(spec["scene"])
    pyluxcore.Init(lambda msg: None)
    os.chdir(os.path.dirname(lxs))
    config_props, scene_props = pyluxcore.Properties(), pyluxcore.Properties()
    pyluxcore.ParseLXS(lxs, config_props, scene_props)
    if not scene_props.GetAllNames("scene.camera."):
        # pyluxcore 2.11.2's ParseLXS gives no camera properties even for a plain LookAt + Camera (seen on
        # every file; RenderConfig then refuses the scene), so LuxCore's default camera stands in for it
        scene_props.Set(pyluxcore.Property("scene.camera.type", "perspective"))
        print("note: ParseLXS gave no camera; LuxCore's default camera stood in", flush=True)
    scene = pyluxcore.Scene()
    scene.Parse(scene_props)
    _luxcore_session(pyluxcore, config_props, scene, spec)


ACCEPTORS = {"mitsuba-3": accept_mitsuba3, "luxcore": accept_luxcore, "luxrender": accept_luxrender}


def main(argv: list[str]) -> int:
    with open(argv[0], encoding="utf-8") as f:
        spec = json.load(f)
    if spec.get("mode") == "accept":
        ACCEPTORS[spec["renderer"]](spec)
        return 0
    images = RENDERERS[spec["renderer"]](spec)
    np.save(spec["out"], np.stack(images))
    return 0


if __name__ == "__main__":
    try:
        code = main(sys.argv[1:])
    except Exception as exc:  # noqa: BLE001 - the parent reports it as one line
        msg = " ".join(str(exc).split())
        sys.stderr.write(f"worker: {type(exc).__name__}: {msg}\n")
        sys.stderr.flush()
        os._exit(1)
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)  # pyluxcore 2.11.2 may abort in its atexit handlers
