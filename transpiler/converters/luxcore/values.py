"""Converters for LuxCoreRender 2.x SDL (rules/luxcore*.yaml); facts from the LuxCore source
(LuxCoreRender/LuxCore src/slg/...), cited per function.

Camera: LuxCore's lookat frame renders like Mitsuba's (checked by rendering: docs/canonical.md section 12,
tests/formats/luxcore/test_luxcore_writer.py::test_probe_luxcore_matches_mitsuba3),
so canonical to_world = transforms.look_at_to_world(orig, target, up); a mirrored canonical camera
(determinant -1, e.g. from a pbrt LookAt) is written as the unmirrored look-at plus a screen window
with its x bounds swapped, which LuxCore renders mirrored (measured: a +x quad moves from column 55 to 8
of 64). fieldofview spans the longer image side (src/slg/cameras/projective.cpp ProjectiveCamera::Update).
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from ... import meshes, transforms
from ...meshio import ply
from .. import Approx, converter, unwrap
from ..common.camera import fov_from_x, fov_to_x as camera_fov_to_x, lookat_of
from ..common.color import spectrum_to_rgb
from ..common.numbers import MAX_CONDITION, as_array, as_float, as_matrix4, as_vec3, condition_clamped, wrap
from ..common.spectrum import clamp_finite, clamp_temperature, conductor_rgb


def _ply_has_normals(filename: Any) -> bool | None:
    """Whether a PLY file's vertices carry nx, ny, nz; None when the file cannot be read (then nothing is said)."""
    path = filename.get("file") if isinstance(filename, dict) else filename
    if not isinstance(path, str):
        return None
    try:
        header = ply.ply_header(path)
    except (OSError, ValueError):
        return None
    vertex = next((e for e in header["elements"] if e["name"] == "vertex"), None)
    names = {p["name"] for p in (vertex or {}).get("properties", [])}
    return {"nx", "ny", "nz"} <= names


@converter(inverse="luxcore.values.ply_shading_out")
def ply_flat_shading(_: Any, filename: Any = None) -> Any:
    """Import of a PLY mesh by a renderer that shades a mesh without normals flat (LuxCore: luxrays
    ExtTriangleMesh uses the geometric normal when the file has none; pbrt plymesh): face_normals is true
    exactly when the file has no vertex normals. An unreadable file says nothing (None: Mitsuba's default).

    Domain: a PLY file name (or {file}): true when its header has no nx, ny, nz, false when it has, None when the
    file cannot be read; exact."""
    has = _ply_has_normals(filename)
    return None if has is None else not has


@converter(inverse=ply_flat_shading)
def ply_shading_out(face_normals: Any, *args: Any) -> Any:
    """Export to such a renderer: nothing to write (its shading follows the file), approximated when the
    canonical mesh is to be smooth but its file (the last argument) has no normals for the target to use.

    Domain: face_normals and the PLY file (last argument): writes nothing (None); reported when face_normals is
    false and the file has no vertex normals."""
    if not face_normals and _ply_has_normals(args[-1] if args else None) is False:
        return Approx(None, "Mitsuba shades a mesh without normals smoothly (computed vertex normals); "
                            "this renderer shades it flat")
    return None


_FLIP_X = np.diag([-1.0, 1.0, 1.0, 1.0])


_FOUR_PI = 4.0 * math.pi


# -- camera -------------------------------------------------------------------------------------
def _mirrored(screenwindow: Any) -> bool:
    if screenwindow is None:
        return False
    sw = np.asarray(screenwindow, dtype=np.float64).reshape(-1)
    return sw.size == 4 and sw[0] > sw[1]


def _default_window(w: float, h: float) -> list[float]:
    """LuxCore's screen window: +-1 on the longer side (src/slg/cameras/projective.cpp Update)."""
    return [-1.0, 1.0, -h / w, h / w] if w >= h else [-w / h, w / h, -1.0, 1.0]


@converter(inverse="luxcore.values.world_to_orig")
def lookat_to_world(orig: Any, target: Any = None, up: Any = None, screenwindow: Any = None, fov: Any = None,
                    width: Any = None, height: Any = None) -> Any:
    """lookat.orig/target/up (defaults target 0 0 0, up 0 0 1; src/slg/scene/parsecamera.cpp) -> canonical to_world;
    a screen window with swapped x bounds mirrors the image (to_world @ Scale(-1, 1, 1)).

    LuxCore renders a perspective camera one pixel low: its raster y is height - filmY - 1
    (src/slg/cameras/perspective.cpp InitRay), so the window it renders is the file's (or the default)
    raised by one pixel. When that rendered window is off centre vertically (LuxCore's default window is,
    by that pixel), and `fov` and the film size are given, the camera is turned up by the angle of the
    offset, atan(offset x tan(fov/2)): exact at the image centre, within offset x tan^2(half the vertical
    fov) pixels at the top and bottom edges, reported; the windows this tool writes are one pixel lower
    than the default, so they render centred and import exact. A horizontal off-centre window is not
    converted (reported).

    Domain: any finite points; only an orig equal to target is degenerate (LuxCore's camera then sits at the
    origin looking along +z). The test is exact: a relative tolerance would call a camera 1e8 from the origin
    looking 1 unit ahead degenerate. A film side <= 0 or a fov outside (0, 180) leaves the window as it is."""
    o = as_vec3(orig, "lookat.orig")
    t = as_vec3(target if target is not None else [0.0, 0.0, 0.0], "lookat.target")
    u = as_vec3(up if up is not None else [0.0, 0.0, 1.0], "up")
    if not np.any(t - o):
        m = np.eye(4)  # LuxCore: camera at the origin looking along +z (src/slg/scene/parsecamera.cpp)
    else:
        m = transforms.look_at_to_world(o, t, u)
    m = m @ _FLIP_X if _mirrored(screenwindow) else m
    if fov is None or width is None or height is None:
        return m
    w, h, f = float(width), float(height), float(fov)
    if not (w > 0 and h > 0 and 0 < f < 180 and math.isfinite(w * h * f)):
        return m
    sw = [float(v) for v in np.asarray(screenwindow, dtype=np.float64).reshape(-1)] \
        if screenwindow is not None and np.size(screenwindow) == 4 else _default_window(w, h)
    y0, y1 = sw[2] + (sw[3] - sw[2]) / h, sw[3] + (sw[3] - sw[2]) / h  # rendered one pixel higher
    offset = (y0 + y1) / 2.0  # in screen units; the longer side spans [-1, 1] over tan(fov/2)
    pixels = offset / ((y1 - y0) / h) if y1 != y0 else 0.0
    notes = []
    if abs(pixels) > 1e-6:
        tan_half = math.tan(math.radians(f) / 2.0)
        phi = math.atan(offset * tan_half)
        c, s = math.cos(phi), math.sin(phi)
        tilt = np.array([[1, 0, 0, 0], [0, c, s, 0], [0, -s, c, 0], [0, 0, 0, 1]], dtype=np.float64)
        m = m @ tilt
        edge = abs(pixels) * (tan_half * (y1 - y0) / 2.0) ** 2
        notes.append(f"LuxCore renders this camera's image {pixels:+.3g} px off centre vertically (its raster y is "
                     f"one pixel off, src/slg/cameras/perspective.cpp InitRay); the camera is turned by "
                     f"{math.degrees(phi):.4g} deg instead: exact at the centre, within {edge:.2g} px at the edges")
    x_offset = (sw[0] + sw[1]) / 2.0 if not _mirrored(screenwindow) else -(sw[0] + sw[1]) / 2.0
    if abs(x_offset) > 1e-9 * max(abs(sw[0]), abs(sw[1]), 1.0):
        notes.append(f"the screen window's horizontal centre {x_offset:+.4g} is not converted")
    return Approx(m, "; ".join(notes)) if notes else m


def _rigid(to_world: Any) -> tuple[np.ndarray, bool]:
    m = as_matrix4(to_world, "camera to_world")
    mirrored = bool(transforms.det(m[:3, :3]) < 0)
    return (m @ _FLIP_X if mirrored else m), mirrored


def _frame(to_world: Any) -> tuple[np.ndarray, str | None]:
    """The unmirrored camera frame (rotation plus translation) of `to_world`, and the reason of a clamp: a 3x3 part
    that is no rotation (scaled, sheared, singular) is replaced by its nearest rotation, the polar factor U V^T
    of its SVD. A projective to_world raises ValueError (camera.lookat_of)."""
    m, _ = _rigid(to_world)
    try:
        lookat_of(m, tol=1e-4)
        return m, None
    except ValueError:
        if not np.array_equal(m[3], [0.0, 0.0, 0.0, 1.0]):
            raise
    u, sv, vt = np.linalg.svd(m[:3, :3])
    r = u @ vt
    if transforms.det(r) < 0:  # a singular part, which _rigid could not unmirror: turn its null axis
        u[:, 2] = -u[:, 2]
        r = u @ vt
    fixed = m.copy()
    fixed[:3, :3] = r
    return fixed, (f"the camera's to_world is not a rotation (singular values {sv[0]:.6g}, {sv[1]:.6g}, "
                   f"{sv[2]:.6g}); LuxCore's look-at takes its nearest rotation: a uniform scale renders the "
                   "same, a non-uniform scale or shear is dropped")


def _lookat(to_world: Any):
    m, reason = _frame(to_world)
    eye, target, up = lookat_of(m, tol=1e-4)
    return eye, target, up, m, reason


@converter(inverse=lookat_to_world)
def world_to_orig(to_world: Any, *_: Any) -> Any:
    """Canonical to_world -> lookat.orig (the camera position).

    Domain: any finite affine 4x4: the translation, exact. A 3x3 part that is no rotation (scaled, sheared,
    singular) is replaced by its nearest rotation (the SVD's polar factor), reported; a mirror (det < 0) is
    written as a swapped screen window (luxcore.values.world_to_screenwindow). Round trip with lookat_to_world 1e-12
    (rotation) and 1e-12 x |eye| (position). A projective or non-finite matrix raises ValueError."""
    eye, _, _, _, reason = _lookat(to_world)
    return wrap(eye.tolist(), reason is not None, reason or "")


@converter(inverse="luxcore.values.world_to_target")
def camera_target(target: Any, *_: Any) -> Any:
    """Import side of lookat.target: consumed by luxcore.values.lookat_to_world.

    Domain: any value, passed through unchanged (exact); luxcore.values.lookat_to_world converts it."""
    return target


@converter(inverse=camera_target)
def world_to_target(to_world: Any, *_: Any) -> Any:
    """Canonical to_world -> lookat.target, max(1, |orig|) along the view direction: one unit ahead near the
    origin, farther for a distant camera, whose direction target - orig would otherwise keep only the digits
    LuxCore's float32 points leave of |orig| (at 1e8, none: the camera looked nowhere).

    Domain: as world_to_orig (a non-rotation 3x3 part is replaced by its nearest rotation, reported; projective
    raises ValueError); the direction target - orig survives float32 to 1e-5 at |orig| up to 1e8."""
    eye, _, _, m, reason = _lookat(to_world)
    forward = m[:3, 2] / np.linalg.norm(m[:3, 2])
    return wrap((eye + max(1.0, float(np.linalg.norm(eye))) * forward).tolist(), reason is not None, reason or "")


@converter(inverse="luxcore.values.world_to_up")
def camera_up(up: Any, *_: Any) -> Any:
    """Import side of up: consumed by luxcore.values.lookat_to_world.

    Domain: any value, passed through unchanged (exact); luxcore.values.lookat_to_world converts it."""
    return up


@converter(inverse=camera_up)
def world_to_up(to_world: Any, *_: Any) -> Any:
    """Canonical to_world -> up (the image's up direction).

    Domain: as world_to_orig: a unit vector, exact for a rotation; a non-rotation 3x3 part is replaced by its
    nearest rotation, reported; projective raises ValueError."""
    _, _, up, _, reason = _lookat(to_world)
    return wrap(up.tolist(), reason is not None, reason or "")


@converter(inverse="luxcore.values.world_to_screenwindow")
def screenwindow(sw: Any, *_: Any) -> Any:
    """Import side of screenwindow: a mirror is folded into to_world; other windows are not converted.

    Domain: a 4-number window is passed on (exact) to luxcore.values.lookat_to_world, which reads only whether its x
    bounds are swapped; anything else is None (LuxCore's default window)."""
    if sw is not None and np.size(sw) == 4:
        return sw
    return None


@converter(inverse=screenwindow)
def world_to_screenwindow(to_world: Any, width: Any = None, height: Any = None) -> list:
    """LuxCore's default screen window (+-1 on the longer side; src/slg/cameras/projective.cpp Update), x bounds
    swapped for a mirrored canonical camera, y bounds lowered by one pixel: PerspectiveCamera::InitRay maps
    film y to raster y = height - filmY - 1 (src/slg/cameras/perspective.cpp), one pixel off the pixel
    centre, which renders the image one pixel low (measured: +0.9 to +1.1 px against Mitsuba 3).

    Domain: any finite 4x4 to_world (only the sign of its determinant is read) and image sizes > 0 (None or 0:
    640 x 480), aspect 1:1000 either way included: exact. A negative size is one pixel, reported; a to_world of
    other than 16 finite values raises ValueError."""
    _, mirrored = _rigid(to_world)
    w, h = float(width or 640), float(height or 480)
    if w < 0 or h < 0:
        sw = world_to_screenwindow(to_world, max(w, 1.0) if w >= 0 else 1.0, max(h, 1.0) if h >= 0 else 1.0)
        return Approx(sw, f"image size {width} x {height} has a negative side; taken as 1 pixel")
    x0, x1, y0, y1 = (-1.0, 1.0, -h / w, h / w) if w >= h else (-w / h, w / h, -1.0, 1.0)
    dy = (y1 - y0) / h
    if mirrored:
        x0, x1 = x1, x0
    return [x0, x1, y0 - dy, y1 - dy]


@converter(inverse="luxcore.values.x_to_fov")
def fov_to_x(fov: Any, width: Any = None, height: Any = None) -> Any:
    """fieldofview (degrees, spans the longer image side; projective.cpp ProjectiveCamera::Update, checked by
    rendering: docs/canonical.md section 12) -> canonical fov along x.

    Domain: as common.camera.fov_to_x (fov in [1e-9, 179.999] degrees, exact; outside clamped and reported; sizes > 0,
    None or 0 meaning 640 x 480, a negative size raises ValueError); round trip with x_to_fov 1e-9 relative."""
    return camera_fov_to_x(fov, "larger", width or 640, height or 480)


@converter(inverse=fov_to_x)
def x_to_fov(fov_x: Any, width: Any = None, height: Any = None) -> Any:
    """Canonical fov along x -> fieldofview along the longer image side.

    Domain: as common.camera.fov_from_x (fov in [1e-9, 179.999] degrees, exact; outside clamped and reported; sizes
    > 0, None or 0 meaning 640 x 480); round trip with fov_to_x 1e-9 relative."""
    return fov_from_x(fov_x, "larger", width or 640, height or 480)


# -- render settings ----------------------------------------------------------------------------
#: LuxCore's path tracer's depth limits when the configuration sets none (src/slg/engines/pathtracer.cpp
#: PathTracer::GetDefaultProps).
LUXCORE_DEFAULT_DEPTHS = {"total": 6, "diffuse": 4, "glossy": 4, "specular": 6}


def _bounces_of_depth(n: int) -> int:
    """Scattering events a LuxCore path depth limit `n` lets through.

    PathTracer::RenderSample (src/slg/engines/pathtracer.cpp) ends a path at the vertex where
    PathDepthInfo::IsLastPathVertex holds (depth + 1 >= limit, src/slg/utils/pathdepthinfo.cpp) and skips direct
    light sampling there unless that vertex is also the first: a limit n >= 2 gives n - 1 bounces (the last
    vertex only adds the MIS-weighted emission its BSDF-sampled ray hits, which completes bounce n - 1), and 0
    or 1 give one bounce (direct light at the first vertex, without MIS). Measured on Bitterli's Cornell box
    against Mitsuba 3: total 6 renders within noise of max_depth 6 (5 bounces), total 5 2.9% darker."""
    return max(n, 2) - 1


@converter(inverse="luxcore.values.bounces_to_depth")
def depth_to_bounces(total: Any, diffuse: Any = None, glossy: Any = None, specular: Any = None) -> Any:
    """path.pathdepth.total (6) -> max_bounces: a LuxCore depth limit n lets n - 1 scattering events through
    (n >= 2; 0 and 1 give direct light: `_bounces_of_depth`). The per-lobe limits (diffuse 4, glossy 4, specular 6
    when unset: PathTracer::GetDefaultProps) have no canonical counterpart: below the total, the diffuse and
    glossy ones bound the canonical max_bounces, as they bound the diffuse and glossy transport that carries most
    of an image's light.

    Domain: integers (a float with an integral value): total n >= 2 with every per-lobe limit (given or LuxCore's
    default) at least n gives n - 1, exact; 0 and 1 give 1, exact (LuxCore samples direct light at the first
    vertex whatever the limit); a diffuse or glossy limit below the total gives that limit's bounces, and a
    specular one below the total is not kept, both reported; a negative total is 0 as LuxCore reads it
    (pathtracer.cpp Max(0, total)), reported. Round trip with bounces_to_depth exact for max_bounces >= 1. A
    non-number raises ValueError."""
    t = int(total)
    if t < 0:  # LuxCore: maxPathDepth.depth = Max(0, path.pathdepth.total) (src/slg/engines/pathtracer.cpp)
        return Approx(1, f"a negative path.pathdepth.total ({t}) is 0 in LuxCore (pathtracer.cpp: Max(0, total)), "
                         "which renders direct light only: 1 bounce")
    given = {"diffuse": diffuse, "glossy": glossy, "specular": specular}
    lobes = {k: max(0, int(v)) if v is not None else LUXCORE_DEFAULT_DEPTHS[k] for k, v in given.items()}
    bounces = _bounces_of_depth(t)
    low = {k: n for k, n in lobes.items() if _bounces_of_depth(n) < bounces}
    if not low:
        return bounces
    limits = ", ".join(f"{k} {n}" + ("" if given[k] is not None else " (LuxCore's default)") for k, n in low.items())
    shading = [n for k, n in low.items() if k != "specular"]
    kept = _bounces_of_depth(min(shading)) if shading else bounces
    return Approx(kept, f"LuxCore's per-lobe depth limits below the total {t} ({limits}) have no canonical "
                        f"counterpart: max_bounces {kept}" + (", the diffuse and glossy limit" if shading else "") +
                        (f"; specular paths there go on to {bounces} bounces" if shading else
                         "; the specular limit is not kept"))


@converter(inverse=depth_to_bounces)
def bounces_to_depth(bounces: Any, *_: Any) -> Any:
    """max_bounces -> a LuxCore path depth limit: bounces + 1 (`_bounces_of_depth`); unlimited (-1) becomes 64.

    Domain: any integer max_bounces: >= 1 exact (b + 1); 0 becomes 1, which still samples direct light at the
    first vertex (LuxCore cannot render emission alone), and unlimited (-1 or any negative) 64, both reported.
    Round trip with depth_to_bounces exact for >= 1."""
    b = int(bounces)
    if b < 0:
        return Approx(64, "LuxCore has no unlimited path depth; 64 (63 bounces)")
    if b == 0:
        return Approx(1, "LuxCore cannot render emission alone: its smallest path depth samples direct light (1 bounce)")
    return b + 1


@converter(inverse="luxcore.values.bounces_to_lobe_depth")
def lobe_depth(v: Any, *_: Any) -> Any:
    """Import side of the per-lobe depths: read by luxcore.values.depth_to_bounces.

    Domain: any value, passed through unchanged (exact); luxcore.values.depth_to_bounces reads it."""
    return v


@converter(inverse=lobe_depth)
def bounces_to_lobe_depth(bounces: Any, *_: Any) -> int:
    """max_bounces -> each per-lobe depth limit, equal to the total's (bounces + 1), so that only the total
    limits the path.

    Domain: any integer: >= 0 gives bounces + 1 and negative (unlimited) 64, as bounces_to_depth (exact in
    effect, not reported)."""
    b = int(bounces)
    return 64 if b < 0 else max(b, 0) + 1


# -- values -------------------------------------------------------------------------------------
def _gray(v: Any) -> Any:
    if isinstance(v, dict) and "rgb" in v:
        return float(np.mean(v["rgb"]))
    return v


def _mean3(values: Any) -> tuple[float, bool]:
    """The mean of three numbers without overflow (components up to the largest float), and whether they differ
    by 1e-9 or more."""
    a = np.asarray(values, dtype=np.float64).reshape(-1)
    if a.size and float(a.max()) == float(a.min()):
        return float(a[0]), False  # a gray: its value exactly (3 x / 3 may be an ulp off)
    with np.errstate(over="ignore", invalid="ignore"):
        m = float(a.mean())
    if not math.isfinite(m) and np.all(np.isfinite(a)):
        m = float((a * 0.25).mean()) * 4.0  # the sum overflowed: a quarter of each is exact and cannot
    return m, float(a.max()) - float(a.min()) >= 1e-9  # Python floats: inf, never a warning


@converter(inverse="luxcore.values.to_rgb")
def mean(v: Any, *_: Any) -> Any:
    """An RGB where one number is meant (LuxCore's RGB asymmetry -> g): the mean, approximated when unequal.

    Domain: an RGB ({"rgb": [r, g, b]} or three numbers) of finite components, up to the largest float: the
    mean, exact for a gray (components within 1e-9 of each other), else reported; a plain number or a
    texture passes through unchanged. Round trip with to_rgb: a number back exactly."""
    if isinstance(v, dict) and "rgb" in v:
        m, unequal = _mean3(v["rgb"])
        return Approx(m, "the RGB value is reduced to its mean") if unequal else m
    if isinstance(v, (list, np.ndarray)) and np.size(v) == 3:
        m, unequal = _mean3(v)
        return Approx(m, "the RGB value is reduced to its mean") if unequal else m
    return v


@converter(inverse=mean)
def to_rgb(v: Any, *_: Any) -> Any:
    """One number -> the same number in each RGB channel.

    Domain: a number (exact): the same value in each channel; any other value (an RGB, a texture) passes through
    unchanged. Round trip with mean exact."""
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return {"rgb": [float(v)] * 3}
    return v


def _times(v: Any, s: Any) -> Any:
    if s is None:
        return v
    if isinstance(s, dict) and "rgb" in s:
        sv = np.asarray(s["rgb"], dtype=float)
    else:
        sv = np.asarray(s, dtype=float).reshape(-1)
        if sv.size not in (1, 3):
            return v
    if isinstance(v, dict) and "rgb" in v:
        base = np.asarray(v["rgb"], dtype=float)
    elif isinstance(v, (int, float)) and not isinstance(v, bool):
        base = np.float64(v)
    else:
        if np.allclose(sv, 1.0):
            return v
        return Approx(v, "a textured colour's gain is not applied")
    with np.errstate(over="ignore", invalid="ignore"):
        prod = base * sv
    prod, over = clamp_finite(prod, "the colour x gain")
    out = np.asarray(prod, dtype=float).reshape(-1).tolist()
    value = out[0] if len(out) == 1 else {"rgb": out}
    return Approx(value, over) if over else value


@converter(inverse="luxcore.values.ungained")
def gained(color: Any, gain: Any = None, power: Any = None, efficiency: Any = None) -> Any:
    """color x gain (LuxCore's emission, constantinfinite, spot, sharpdistant; src/slg/scene/parselights.cpp, parsematerials.cpp). A power
    normalisation (power x efficiency > 0) needs the emitter's area and is not applied.

    Domain: a colour (number or RGB) times a gain (None, a number, an RGB or 1 or 3 numbers): the exact product
    (negative kept, as LuxCore multiplies); a product beyond the largest float is clamped to it; a texture with
    a gain other than 1, or P x efficiency > 0 (the power normalisation, which needs the area), is not applied;
    each reported. Round trip with ungained exact (written with gain 1)."""
    v = _times(color, gain)
    if power is not None and efficiency is not None and float(power) * float(efficiency) > 0:
        value = v.value if isinstance(v, Approx) else v
        return Approx(value, "LuxCore's power/efficiency normalisation (P x efficacy / (pi A Y)) is not applied")
    return v


@converter(inverse=gained)
def ungained(v: Any, *_: Any) -> Any:
    """Canonical emission -> LuxCore colour, written with gain 1.

    Domain: any canonical emission value, passed through unchanged and written with gain 1 (exact); round trip
    with gained exact."""
    return v


def _y(rgb: Any) -> float:
    """LuxCore's luminance of an RGB (luxrays Spectrum::Y, include/luxrays/core/color/color.h)."""
    return 0.212671 * float(rgb[0]) + 0.715160 * float(rgb[1]) + 0.072169 * float(rgb[2])


def _bool(v: Any, default: bool) -> bool:
    if v is None:
        return default
    if isinstance(v, str):
        return v.strip().lower() in ("1", "true")
    return bool(np.asarray(v).reshape(-1)[0]) if np.size(v) else default


def _constant_rgb(v: Any) -> list | None:
    if isinstance(v, dict) and "rgb" in v:
        return [float(x) for x in v["rgb"]]
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return [float(v)] * 3
    return None


@converter(inverse="luxcore.values.radiance_to_emission")
def emission_radiance(color: Any, gain: Any = None, power: Any = None, efficiency: Any = None,
                      normalizebycolor: Any = True, gain_normalizebycolor: Any = False, theta: Any = 90.0,
                      shape: Any = None) -> Any:
    """A material's emission -> the radiance of the object's area light (src/slg/materials/material.cpp
    UpdateEmittedFactor, GetEmittedRadiance; src/slg/lights/trianglelight.cpp). With P x efficiency > 0:
    Le = emission x gain x P x efficiency / (Y(emission) x K x A), Y dropped when normalizebycolor is false,
    K = pi (theta 90), 2 pi (1 - cos theta) (0 < theta < 90) or 1 (theta 0), A = the world area of the
    object's whole mesh (TriangleLight::Preprocess: mesh->GetMeshArea(localToWorld), one per object).
    Without it, Le = emission x gain (/ Y(emission) with emission.gain.normalizebycolor). `shape` is the
    canonical shape holding the emitter (`@parent`).

    Domain: power, efficiency >= 0 (negative clamped to 0), theta in [0, 90] degrees (clamped), any mesh:
    zero-area triangles add nothing, a mesh of zero area emits nothing (reported); a factor P x eff / Y that
    underflows to 0 is LuxCore's plain-gain fallback; a radiance beyond the largest float is clamped to it,
    reported."""
    v = _times(color, gain)
    if isinstance(v, Approx):
        return v
    rgb = _constant_rgb(color)
    p = max(0.0, float(_gray(power) if power is not None else 0.0))
    eff = max(0.0, float(_gray(efficiency) if efficiency is not None else 0.0))
    th = min(max(float(theta if theta is not None else 90.0), 0.0), 90.0)
    cone = None if th >= 90.0 else (f"LuxCore emits only within {th:g} degrees of the normal; the area light "
                                    "emits over the whole hemisphere")
    y = _y(rgb) if rgb is not None else None
    factor = p * eff
    if factor > 0 and _bool(normalizebycolor, True):
        factor = factor / y if y is not None and y > 0 else math.inf
    if not (factor > 0 and math.isfinite(factor)):
        # LuxCore falls back to the plain gain (a black, infinite or NaN factor; material.cpp).
        if _bool(gain_normalizebycolor, False):
            if y is None:
                return Approx(v, "a textured emission's gain normalisation by its luminance is not applied")
            v = _times(v, 1.0 / y) if y > 0 else v
        return Approx(v, cone) if cone else v
    if rgb is None:
        return Approx(v, "a textured emission: LuxCore's power normalisation (P x efficiency / (pi A Y)) is not applied")
    area, why = (None, "the emitting shape is unknown") if shape is None else meshes.shape_world_area(shape)
    if area is None:
        return Approx(v, f"LuxCore's power normalisation (P x efficiency / (pi A Y)) is not applied: {why}")
    if area <= 0:
        return Approx(_times(v, 0.0), "the emitting mesh has no area; LuxCore emits nothing")
    # 2 pi (1 - cos theta) written as 4 pi sin^2(theta / 2): the same number without the cancellation that
    # makes it 0 below theta ~ 1e-6 degrees (and the division by it fail).
    k = math.pi if th >= 90.0 else (4.0 * math.pi * math.sin(math.radians(th) / 2.0) ** 2 if th > 0 else 1.0)
    # (v / Y) x (P eff / (K A)) rather than v x (P eff / Y) / (K A): the normalised colour is bounded, so a
    # luminance near the smallest float cannot overflow the factor; an overflowing product is clamped (_times)
    if _bool(normalizebycolor, True):
        v, pe = ({"rgb": [float(c) / y for c in v["rgb"]]} if isinstance(v, dict) else float(v) / y), p * eff
    else:
        pe = factor
    with np.errstate(over="ignore"):
        s = pe / (k * area)
    out, over = unwrap(_times(v, s if math.isfinite(s) else float(np.finfo(np.float64).max)))
    if not math.isfinite(s):
        over = "P x efficiency / (K A) overflows; clamped to the largest float"
    why = "; ".join(w for w in (cone, over) if w)
    return Approx(out, why) if why else out


@converter(inverse=emission_radiance)
def radiance_to_emission(v: Any, *_: Any) -> Any:
    """Canonical radiance -> LuxCore emission, written with gain 1, power 0 and efficiency 0 (no normalisation).

    Domain: any canonical radiance, passed through unchanged and written with gain 1, power 0 and efficiency 0
    (exact); round trip with emission_radiance exact."""
    return v


@converter(inverse="luxcore.values.intensity_to_point")
def point_intensity(color: Any, gain: Any = None, power: Any = None, efficiency: Any = None) -> Any:
    """LuxCore point/sphere light: intensity I = color x gain / (4 pi) W/sr (src/slg/lights/pointlight.cpp).

    Domain: a colour (number or RGB) and gain as luxcore.values.gained: I = colour x gain / (4 pi), exact to round-off
    (round trip with intensity_to_point 1e-12 relative); with P x efficiency > 0, I = c x P x eff / (4 pi Y(c)),
    a black colour giving 0; products beyond the largest float clamped to it and a textured colour not
    normalised, reported."""
    if power is not None and efficiency is not None and float(power) * float(efficiency) > 0:
        # With power: I = color x gain x P x efficacy / (4 pi Y(color x gain)) (pointlight.cpp).
        c = _times(color, gain)
        over = c.reason if isinstance(c, Approx) else None
        c = c.value if isinstance(c, Approx) else c
        rgb = c["rgb"] if isinstance(c, dict) and "rgb" in c else ([float(c)] * 3 if isinstance(c, (int, float)) else None)
        if rgb is None:
            return Approx(c, "a textured point light colour: its power normalisation is not applied")
        y = 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]
        # x / y first: each channel over the luminance is at most 1/0.0722, so a subnormal colour cannot
        # overflow (x * (P e / (4 pi y)) made inf and 0 * inf = nan; found by tests/properties/test_properties_values.py)
        k, big = clamp_finite(float(power) * float(efficiency) / _FOUR_PI, "the point light's power x efficiency")
        with np.errstate(over="ignore"):
            out, big2 = clamp_finite(np.array([x / y * k if y > 0 else 0.0 for x in rgb]),
                                     "the point light's intensity")
        value = {"rgb": [float(x) for x in out]}
        reason = "; ".join(r for r in (over, big, big2) if r)
        return Approx(value, reason) if reason else value
    v = gained(color, gain)
    reason = v.reason if isinstance(v, Approx) else None
    value = _times(v.value if isinstance(v, Approx) else v, 1.0 / _FOUR_PI)
    return Approx(value, reason) if reason else value


@converter(inverse=point_intensity)
def intensity_to_point(v: Any, *_: Any) -> Any:
    """Canonical intensity (W/sr) -> LuxCore point colour = 4 pi I, written with gain 1.

    Domain: a canonical intensity (number or RGB): 4 pi x I, exact to round-off (round trip with point_intensity
    1e-12 relative); a product beyond the largest float is clamped to it, reported; a texture passes through."""
    return _times(v, _FOUR_PI)


@converter(inverse="luxcore.values.untransformed_point")
def transformed_point(position: Any, transform: Any = None) -> list:
    """A light's position through its transformation (light to world).

    Domain: any finite 3-vector and finite 4x4 transformation: exact to round-off (affine; a projective w
    divides, as LuxCore does). A transformation that sends the point to infinity (w = 0) is applied by its
    affine part, and a result beyond the largest float is clamped to it, both reported; a wrong count of values
    raises ValueError. Round trip with untransformed_point exact (the world point is written untransformed)."""
    p = as_vec3(position if position is not None else [0, 0, 0], "position")
    if transform is None:
        return p.tolist()
    m = as_matrix4(transform, "light transformation")
    with np.errstate(over="ignore", invalid="ignore"):
        q = m @ np.append(p, 1.0)
    reason = None
    if q[3] != 1.0:  # projective: LuxCore's Transform * Point divides by w (include/luxrays/core/geometry/transform.h)
        if q[3] == 0 or not np.isfinite(q[3]):
            reason = "the light transformation sends the position to infinity (w = 0); its affine part is used"
        else:
            with np.errstate(over="ignore"):
                q = q / q[3]
    p, over = clamp_finite(q[:3], "the transformed light position")
    reason = "; ".join(r for r in (reason, over) if r) or None
    return wrap(np.asarray(p).tolist(), reason is not None, reason or "")


@converter(inverse=transformed_point)
def untransformed_point(position: Any, *_: Any) -> list:
    """A world position, written with no transformation.

    Domain: any finite 3-vector, written unchanged (exact) with no transformation; round trip exact. Not 3
    finite numbers raises ValueError."""
    return as_vec3(position, "position").tolist()


#: LuxCore's default light direction in light space: sharpdistant and distant `direction`, sun and sky2 `dir`
#: (src/slg/scene/parselights.cpp: Property(propName + ".direction")(Vector(0.f, 0.f, 1.f)) and
#: Property(propName + ".dir")(0.f, 0.f, 1.f)).
DEFAULT_DIRECTION = (0.0, 0.0, 1.0)


def unit_direction(direction: Any, linear: Any = None, what: str = "direction") -> tuple[list, str | None]:
    """`linear` (a 3x3 matrix, or None for the identity) times `direction`, normalised, and the reason of a
    clamp (None when there was none).

    A zero-length direction is LuxCore's DEFAULT_DIRECTION (LuxCore itself would normalise it to NaN); a
    direction that a singular `linear` sends to zero goes through the nearest matrix of condition number
    MAX_CONDITION instead (_common.condition_clamped). The vector and the matrix are scaled to a largest
    entry of 1 first (a direction does not depend on either's length), so no finite input overflows."""
    d = as_vec3(direction if direction is not None else DEFAULT_DIRECTION, what)
    reasons = []
    big = float(np.abs(d).max())
    if big == 0:
        d = np.array(DEFAULT_DIRECTION)
        reasons.append(f"a zero-length {what} is LuxCore's default (0, 0, 1) in light space "
                       "(src/slg/scene/parselights.cpp)")
    else:
        d = d / big
    if linear is not None:
        m = np.asarray(linear, dtype=np.float64).reshape(3, 3)
        mbig = float(np.abs(m).max())
        m = m / mbig if mbig > 0 else m
        w = m @ d
        if not np.any(w):
            fixed, _ = condition_clamped(m)  # the identity for an all-zero matrix
            w = fixed @ d
            reasons.append(f"the transformation is zero; the {what} is taken untransformed" if mbig == 0 else
                           f"the transformation is singular and sends the {what} to zero; its smallest singular "
                           f"values were raised to 1/{MAX_CONDITION:.0e} of the largest")
        d = w / float(np.abs(w).max())
    return (d / np.linalg.norm(d)).tolist(), "; ".join(reasons) or None


@converter(inverse="luxcore.values.untransformed_direction")
def transformed_direction(direction: Any, transform: Any = None) -> Any:
    """A light's direction through its transformation (light to world: its 3x3 part), normalised.

    Domain: any finite 3-vector and finite 4x4 transformation (mirrored, singular, translated or scaled
    any amount): a unit vector, exact to round-off (|d| = 1 to 1e-15). A zero-length direction becomes LuxCore's
    default (0, 0, 1) in light space and a direction a singular transformation sends to zero goes through the
    nearest matrix of condition 1e12, both reported; a wrong count of values raises ValueError."""
    m = None if transform is None else as_matrix4(transform, "light transformation")[:3, :3]
    d, reason = unit_direction(direction, m, "light direction")
    return wrap(d, reason is not None, reason or "")


@converter(inverse=transformed_direction)
def untransformed_direction(direction: Any, *_: Any) -> Any:
    """A world direction, written normalised with no transformation.

    Domain: any finite 3-vector; round trip with transformed_direction 1e-15 absolute (a unit vector back
    unchanged). A zero-length direction is written as LuxCore's default (0, 0, 1), reported."""
    return transformed_direction(direction)


@converter(inverse="luxcore.values.degrees_to_sigma")
def sigma_to_degrees(sigma: Any) -> Any:
    """roughmatte sigma is used as radians (src/slg/materials/roughmatte.cpp) -> canonical Oren-Nayar degrees, at most 90.

    Domain: sigma in [0, pi/2] radians. Above, clamped to 90 degrees; a negative sigma is taken by its
    magnitude (the Oren-Nayar terms depend on sigma^2); both reported."""
    if isinstance(sigma, dict):
        return sigma
    s = float(sigma)
    d = math.degrees(abs(s))
    if d > 90.0:
        return Approx(90.0, "an Oren-Nayar sigma above 90 degrees saturates; clamped to 90")
    return wrap(d, s < 0, "a negative roughmatte sigma taken by its magnitude (the model depends on sigma^2)")


@converter(inverse=sigma_to_degrees)
def degrees_to_sigma(deg: Any) -> Any:
    """Canonical Oren-Nayar sigma (degrees) -> roughmatte sigma (radians). Domain: any finite number (exact)."""
    if isinstance(deg, dict):
        return deg
    return math.radians(float(deg))


@converter(inverse="luxcore.values.ks_to_glossy")
def glossy_ks(ks: Any, index: Any = None) -> Any:
    """glossy2/glossycoating ks; with index > 0 LuxCore uses ks x ((n-1)/(n+1))^2 (src/slg/materials/glossy2.cpp).

    Domain: ks (number, RGB or texture) and index (None, a number or a gray RGB): index > 0 gives ks x
    ((n-1)/(n+1))^2 (IOR 1 gives 0), exact to round-off; index <= 0 or None keeps ks (exact, as LuxCore); a
    textured index is not applied, reported. Round trip with ks_to_glossy exact (written with index 0)."""
    n = _gray(index)
    if isinstance(n, dict):
        return Approx(ks, "a textured glossy index is not applied (ks kept as the reflectance)")
    if n is not None and float(n) > 0:
        n = float(n)
        return _times(ks, ((n - 1.0) / (n + 1.0)) ** 2)
    return ks


@converter(inverse=glossy_ks)
def ks_to_glossy(ks: Any, *_: Any) -> Any:
    """Canonical specular reflectance at normal incidence -> ks, written with index 0.

    Domain: any reflectance, passed through unchanged and written with index 0 (exact); round trip with
    glossy_ks exact."""
    return ks


@converter(inverse="luxcore.values.ior_to_ks")
def ks_to_ior(ks: Any, index: Any = None) -> Any:
    """glossycoating: the coat's normal-incidence reflectance ks -> an IOR, n = (1 + sqrt F0) / (1 - sqrt F0)
    (or the index itself when given).

    Domain: ks = F0 in [0, 0.999]: n = (1 + sqrt F0) / (1 - sqrt F0) in [1, 3998], exact to round-off; outside
    clamped into it, a coloured ks reduced to its mean and a textured one IOR 1.5, each reported; an index > 0
    is the IOR itself (exact). Round trip with ior_to_ks 1e-9 relative back to max(n, 1/n) for n in [1e-3, 1e3]."""
    n_index = _gray(index)
    if n_index is not None and not isinstance(n_index, dict) and float(n_index) > 0:
        return float(n_index)
    f0 = _gray(ks)
    if isinstance(f0, dict):
        return Approx(1.5, "a textured coating reflectance becomes IOR 1.5")
    f0 = float(f0)
    clamped = min(max(f0, 0.0), 0.999)
    s = math.sqrt(clamped)
    n = (1.0 + s) / (1.0 - s)
    reasons = []
    if isinstance(ks, dict) and "rgb" in ks and float(max(ks["rgb"])) - float(min(ks["rgb"])) > 1e-9:
        reasons.append("a coloured coating reflectance is reduced to one IOR")
    if clamped != f0:
        reasons.append(f"a coating reflectance of {f0:g} is clamped to {clamped:g} (IOR {n:.6g})")
    return wrap(n, bool(reasons), "; ".join(reasons))


@converter(inverse=ks_to_ior)
def ior_to_ks(ior: Any, *_: Any) -> float:
    """A coating's IOR -> the normal-incidence reflectance ((n-1)/(n+1))^2.

    Domain: any IOR n > 0: F0 = ((n-1)/(n+1))^2 in [0, 1), exact to round-off (n and 1/n give the same F0); n <=
    0 is clamped to 1 (ks 0), reported; a non-number raises ValueError."""
    try:
        n = float(ior)
    except (TypeError, ValueError):
        raise ValueError(f"a coating IOR must be a number, got {ior!r}") from None
    if not n > 0:
        return Approx(0.0, f"a coating IOR of {n:g} <= 0 is clamped to 1 (no reflection): ks 0")
    return ((n - 1.0) / (n + 1.0)) ** 2


# metal2 presets: LuxCore's spectral tables reduced to RGB, as pyluxcore 2.11.2 prints them
# (src/slg/textures/fresnel/fresnelpreset.cpp).
_PRESETS = {
    "aluminium": ((1.4116, 0.9283, 0.5787), (7.7377, 6.6217, 5.3420)),
    "silver": ((0.1295, 0.1223, 0.1516), (4.0647, 3.3002, 2.3772)),
    "gold": ((0.0981, 0.3737, 1.5706), (3.3536, 2.5260, 1.7678)),
    "copper": ((0.1121, 0.9802, 1.2103), (3.3117, 2.5754, 2.3627)),
    "amorphous carbon": ((2.4502, 2.3509, 2.1683), (0.7292, 0.8435, 0.8963)),
}


@converter(inverse="luxcore.values.preset_of")
def metal_preset(name: Any) -> tuple:
    """metal2 `preset` -> (eta, k) as RGB (fresnelpreset.cpp); an unknown name is an error in LuxCore too.

    Domain: the five names of LuxCore's metal2 presets (aluminium, silver, gold, copper, amorphous carbon; case
    and surrounding spaces ignored) -> their RGB n and k, exact; an unknown name raises ValueError."""
    key = str(name).strip().lower()
    if key not in _PRESETS:
        raise ValueError(f"unknown metal2 preset {name!r} (LuxCore knows {', '.join(sorted(_PRESETS))})")
    n, k = _PRESETS[key]
    return {"rgb": list(n)}, {"rgb": list(k)}


@converter(inverse=metal_preset)
def preset_of(eta: Any, k: Any = None) -> Any:
    """Never written: export gives n and k (see luxcore.conductor_rgb).

    Domain: any (eta, k): returns None, nothing is written (export gives n and k through conductor_rgb_n/k)."""
    return None


@converter(inverse="luxcore.values.conductor_rgb_n")
def conductor_n(v: Any, *_: Any) -> Any:
    """metal2 n / k as given (RGB or a texture).

    Domain: any metal2 n (RGB or texture), passed through unchanged (exact)."""
    return v


def _conductor_rgb(v: Any, index: int) -> Any:
    if isinstance(v, dict) and "named" in v:
        res = conductor_rgb(v["named"])
        pair = res.value if isinstance(res, Approx) else res
        return Approx({"rgb": [float(x) for x in pair[index]]}, f"named conductor {v['named']} reduced to RGB")
    if isinstance(v, dict) and "spectrum" in v:
        res = spectrum_to_rgb(v["spectrum"])
        res = res.value if isinstance(res, Approx) else res
        rgb = res["rgb"] if isinstance(res, dict) else res
        return Approx({"rgb": [float(x) for x in np.asarray(rgb, dtype=float).reshape(-1)[:3]]},
                      "sampled spectrum reduced to RGB")
    return v


@converter(inverse=conductor_n)
def conductor_rgb_n(v: Any, *_: Any) -> Any:
    """Canonical eta (rgb, named spectrum, sampled spectrum) -> metal2 n as RGB.

    Domain: a canonical eta: an RGB or texture passes unchanged (exact); a named conductor or a sampled spectrum
    is reduced to RGB (common.spectrum.conductor_rgb, common.color.spectrum_to_rgb), reported."""
    return _conductor_rgb(v, 0)


@converter(inverse="luxcore.values.conductor_rgb_k")
def conductor_k(v: Any, *_: Any) -> Any:
    """metal2 k as given.

    Domain: any metal2 k (RGB or texture), passed through unchanged (exact)."""
    return v


@converter(inverse=conductor_k)
def conductor_rgb_k(v: Any, *_: Any) -> Any:
    """Canonical k -> metal2 k as RGB.

    Domain: a canonical k: an RGB or texture passes unchanged (exact); a named conductor or a sampled spectrum
    is reduced to RGB, reported."""
    return _conductor_rgb(v, 1)


@converter(inverse="luxcore.values.gamma_out")
def gamma(g: Any) -> Any:
    """imagemap gamma (default 2.2, a pure power law on every format, EXR and HDR too; include/slg/imagemap/imagemap.h, src/slg/core/colorspace.cpp) -> canonical gamma.

    Domain: any number (exact, a float); a non-number raises ValueError. Round trip with gamma_out exact."""
    return as_float(g, "imagemap gamma")


@converter(inverse=gamma)
def gamma_out(g: Any, *_: Any) -> Any:
    """Canonical gamma -> LuxCore's power law: "srgb" becomes 2.2 (the sRGB curve is not a power law).

    Domain: a number (exact) or a named curve ("srgb": gamma 2.2, reported); round trip with gamma exact for
    numbers."""
    if isinstance(g, str):
        return Approx(2.2, "LuxCore's gamma is a pure power law; the sRGB curve is written as gamma 2.2")
    return float(g)


@converter(inverse="luxcore.values.pair_scale")
def pair(v: Any) -> tuple:
    """mapping.uvscale (2 numbers) -> (uscale, vscale).

    Domain: one finite number (used for both) or two (exact; values after the second are ignored); round trip
    with pair_scale exact. No number, or a non-finite one, raises ValueError."""
    a, _ = as_array(v, "mapping pair")
    a = a.reshape(-1)
    if a.size == 0:
        raise ValueError("a mapping pair needs one or two numbers, got none")
    if a.size == 1:
        a = np.repeat(a, 2)
    return float(a[0]), float(a[1])


@converter(inverse=pair)
def pair_scale(u: Any, v: Any = None, *_: Any) -> list:
    """(uscale, vscale) -> mapping.uvscale; a missing one is 1.

    Domain: two numbers, a missing one 1: the list, exact; round trip with pair exact."""
    return [float(1.0 if u is None else u), float(1.0 if v is None else v)]


@converter(inverse="luxcore.values.pair_delta")
def pair_delta_in(v: Any) -> tuple:
    """mapping.uvdelta -> (uoffset, voffset).

    Domain: one or two numbers as luxcore.values.pair (exact); round trip with pair_delta exact."""
    return pair(v)


@converter(inverse=pair_delta_in)
def pair_delta(u: Any, v: Any = None, *_: Any) -> list:
    """(uoffset, voffset) -> mapping.uvdelta; a missing one is 0.

    Domain: two numbers, a missing one 0: the list, exact; round trip with pair_delta_in exact."""
    return [float(0.0 if u is None else u), float(0.0 if v is None else v)]


@converter(inverse="luxcore.values.checker_scale_out")
def checker_scale(v: Any) -> tuple:
    """checkerboard2d checks are 1 uv wide (as pbrt's; src/slg/textures/checkerboard.cpp), canonical ones
    0.5: the canonical scale is half LuxCore's.

    Domain: one or two finite numbers (as luxcore.values.pair): halved, exact (a power of two; a subnormal loses its
    last bit); round trip with checker_scale_out exact."""
    u, w = pair(v)
    return u / 2.0, w / 2.0


@converter(inverse=checker_scale)
def checker_scale_out(u: Any, v: Any = None, *_: Any) -> list:
    """Canonical checkerboard scale -> LuxCore uvscale (doubled).

    Domain: two finite numbers, a missing one 0.5: doubled, exact; a doubled value beyond the largest float
    (|scale| > 8.9e307) is clamped to it, reported. Round trip with checker_scale exact."""
    pair = [2.0 * float(0.5 if u is None else u), 2.0 * float(0.5 if v is None else v)]
    fixed, over = clamp_finite(np.array(pair), "the doubled checkerboard scale")
    return Approx([float(x) for x in fixed], over) if over else pair


@converter(inverse="luxcore.values.wrap_out")
def wrap_mode(v: Any) -> str:
    """imagemap wrap repeat|black|white|clamp -> canonical repeat|black|one|clamp.

    Domain: the names repeat, black, white, clamp (white -> one; others unchanged); any other name passes
    through unchanged."""
    return {"white": "one"}.get(str(v), str(v))


@converter(inverse=wrap_mode)
def wrap_out(v: Any, *_: Any) -> Any:
    """Canonical wrap -> LuxCore's; mirror has no counterpart (repeat).

    Domain: the names one, repeat, black, clamp (exact); any other (mirror) becomes repeat, reported."""
    s = str(v)
    if s == "one":
        return "white"
    if s in ("repeat", "black", "clamp"):
        return s
    return Approx("repeat", f"LuxCore has no {s!r} wrap mode; repeat")


@converter(inverse="luxcore.values.filter_out")
def filter_mode(v: Any) -> str:
    """imagemap filter linear|nearest -> canonical bilinear|nearest.

    Domain: the names nearest (exact) and linear -> bilinear; any other name becomes bilinear."""
    return "nearest" if str(v) == "nearest" else "bilinear"


@converter(inverse=filter_mode)
def filter_out(v: Any, *_: Any) -> Any:
    """Canonical filter -> linear|nearest (trilinear/EWA become linear).

    Domain: the names nearest and bilinear (exact); any other (trilinear, ewa) becomes linear, reported."""
    s = str(v)
    if s == "nearest":
        return "nearest"
    return "linear" if s == "bilinear" else Approx("linear", f"LuxCore filters images linearly or not at all; {s} is linear")


@converter(inverse="luxcore.values.blackbody_out")
def blackbody(t: Any) -> dict:
    """blackbody texture temperature -> a blackbody value; LuxCore's own scale (normalize false) is not
    the canonical Planck radiance, so the value is reported approximated by the rule.

    Domain: a temperature in [1, 1e7] K: {blackbody: T, scale: 1}, exact; T <= 0 emits nothing (scale 0) and
    other temperatures are clamped into the range, reported; a non-number raises ValueError. Round trip with
    blackbody_out exact inside the range."""
    temp, black, why = clamp_temperature(t)
    value = {"blackbody": temp, "scale": 0.0 if black else 1.0}
    return Approx(value, why) if why else value


@converter(inverse=blackbody)
def blackbody_out(v: Any, *_: Any) -> Any:
    """A blackbody value -> its temperature.

    Domain: a canonical blackbody -> its temperature (exact); any other value passes through. Round trip with
    blackbody exact for T in [1, 1e7] K."""
    return float(v["blackbody"]) if isinstance(v, dict) and "blackbody" in v else v


@converter(inverse="luxcore.values.flat")
def rows3(v: Any) -> np.ndarray:
    """An inlinedmesh list (3n numbers) -> n x 3 rows.

    Domain: a flat list of 3n finite numbers -> n x 3 rows, exact; a count not a multiple of 3 raises
    ValueError. Round trip with flat exact."""
    return np.asarray(v, dtype=np.float64).reshape(-1, 3)


@converter(inverse="luxcore.values.flat")
def rows3_int(v: Any) -> np.ndarray:
    """inlinedmesh faces (3m integers) -> m x 3 rows.

    Domain: a flat list of 3m integers -> m x 3 int64 rows, exact (a float index is truncated); a count not a
    multiple of 3 raises ValueError. Round trip with flat exact."""
    return np.asarray(v, dtype=np.int64).reshape(-1, 3)


@converter(inverse=rows3)
def flat(v: Any) -> np.ndarray:
    """Rows -> one flat list.

    Domain: any array of rows -> one flat list, exact; round trip with rows3 / rows3_int exact."""
    return np.asarray(v).reshape(-1)


@converter(inverse="luxcore.values.uvs_bottom")
def uvs_top(v: Any) -> np.ndarray:
    """inlinedmesh uvs (v = 0 at the image top, src/slg/imagemap/imagemap.cpp GetTexel) -> canonical inline uvs (v = 0 at the bottom).

    Domain: 2n finite numbers (u, v pairs): v -> 1 - v, exact to round-off (1e-9 absolute round trip with
    uvs_bottom at |v| <= 1e6); an odd count raises ValueError."""
    a = np.asarray(v, dtype=np.float64).reshape(-1, 2).copy()
    a[:, 1] = 1.0 - a[:, 1]
    return a


@converter(inverse=uvs_top)
def uvs_bottom(v: Any) -> np.ndarray:
    """Canonical inline uvs -> LuxCore's (v flipped), flat.

    Domain: 2n finite numbers: v -> 1 - v, flat, exact to round-off (round trip with uvs_top 1e-9 absolute at
    |v| <= 1e6); an odd count raises ValueError."""
    a = np.asarray(v, dtype=np.float64).reshape(-1, 2).copy()
    a[:, 1] = 1.0 - a[:, 1]
    return a.reshape(-1)


@converter(inverse="luxcore.values.mapping_out")
def mapping(v: Any) -> Any:
    """uvmapping2d -> canonical uv; other LuxCore mappings are kept by name (approximated).

    Domain: the name uvmapping2d -> uv (exact); any other LuxCore mapping (uvrandommapping2d, globalmapping3d,
    ...) is kept by name, reported."""
    s = str(v)
    return "uv" if s == "uvmapping2d" else Approx(s, f"the {s} texture mapping is not converted")


@converter(inverse=mapping)
def mapping_out(v: Any, *_: Any) -> Any:
    """Canonical uv -> uvmapping2d.

    Domain: the name uv -> uvmapping2d (exact); any other mapping is written as uvmapping2d, reported."""
    s = str(v)
    return "uvmapping2d" if s == "uv" else Approx("uvmapping2d", f"the {s} texture mapping is written as uv")


@converter(inverse="luxcore.values.sigma_times_scale")
def scaled_sigma(v: Any) -> Any:
    """A volume coefficient (per scene unit) as it is; a textured one (a density grid) becomes 1.

    Domain: a volume coefficient (number or RGB), passed through unchanged (exact); a textured one (a density
    grid) becomes 1, reported. Round trip with sigma_times_scale exact for scale 1."""
    if isinstance(v, dict) and "texture" in v:
        return Approx(1.0, "a textured volume coefficient (density grid) is not converted; 1")
    return v


@converter(inverse=scaled_sigma)
def sigma_times_scale(v: Any, scale: Any = None) -> Any:
    """Canonical sigma x scale -> LuxCore's coefficient (LuxCore has no scale).

    Domain: a coefficient (number or RGB) times the medium's scale (None is 1): the exact product, clamped to
    the largest float beyond it, reported; a texture with a scale other than 1 is not scaled, reported."""
    return _times(v, scale) if scale is not None else v


@converter(inverse="luxcore.values.gray_value")
def float_value(v: Any) -> Any:
    """constfloat1 value as it is.

    Domain: any value, passed through unchanged (exact); round trip with gray_value exact."""
    return v


@converter(inverse=float_value)
def gray_value(v: Any, *_: Any) -> Any:
    """A gray colour -> its one number (constfloat1 takes exactly one; the rule's export_when ensures gray).

    Domain: a number or a gray RGB (the rule exports only grays): its one number, exact (a non-gray RGB gives
    its mean); a texture passes through. Round trip with float_value exact."""
    g = _gray(v)
    return float(g) if isinstance(g, (int, float)) else v


@converter(inverse="luxcore.values.count_to_haltspp")
def haltspp(v: Any) -> int | Approx:
    """LuxCore `batch.haltspp` to the canonical sample_count (samples per pixel; 0 = no limit). One value is the
    samples per pixel; two are the eye-path and the light-path samples per pixel, each 0 for no limit
    (src/slg/film/filmparse.cpp Film::ParseHaltConditions haltSPP_PixelNormalized, haltSPP_ScreenNormalized;
    film.cpp Film::CheckHaltConditions): the eye-path count is the canonical one.

    Domain: one or two non-negative integers: one exact; two exact when the light-path count is 0, else the
    eye-path count, Approx (the light-path limit has no counterpart). Another count or a negative or non-integer
    value raises ValueError."""
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    if a.size not in (1, 2) or not np.all(np.isfinite(a)) or np.any(a < 0) or np.any(a != np.round(a)):
        raise ValueError(f"batch.haltspp takes one or two non-negative integers, got {v!r}")
    eye = int(a[0])
    if a.size == 2 and a[1] != 0:
        return Approx(eye, f"the light-path limit of {int(a[1])} samples per pixel has no counterpart (the "
                           f"eye-path limit {eye} is kept; film.cpp Film::CheckHaltConditions)")
    return eye


@converter(inverse=haltspp)
def count_to_haltspp(v: Any) -> int:
    """Canonical sample_count to LuxCore `batch.haltspp` (one value: samples per pixel, 0 = no limit).

    Domain: a non-negative integer: exact; a negative or non-integer value raises ValueError."""
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    if a.size != 1 or not np.isfinite(a[0]) or a[0] < 0 or a[0] != round(a[0]):
        raise ValueError(f"a sample count is one non-negative integer, got {v!r}")
    return int(a[0])
