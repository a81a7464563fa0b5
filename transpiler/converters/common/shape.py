"""Shape parameters more than one format spells alike: pbrt's mesh orientation (pbrt-v3, pbrt-v4 and
LuxRender 1.x), Mitsuba's sphere centre, disk and cylinder frames, point positions and directions, and its uv origin
flag (0.6 and 3)."""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from ... import transforms
from .. import Approx, converter


def _mat(m: Any) -> np.ndarray:
    return np.eye(4) if m is None else np.asarray(m, dtype=np.float64).reshape(4, 4)


@converter(inverse="common.shape.world_to_mitsuba_sphere")
def mitsuba_sphere_to_world(to_world: Any, center: Any = None) -> np.ndarray:
    """Mitsuba sphere `center` folded into the transform: to_world . Translate(center) (Mitsuba src/shapes/sphere.cpp).

    Domain: a 4x4 toWorld (None is the identity) and a centre 3-vector (None is the origin): exact composition
    to_world . T(centre) (1e-13 of the magnitudes); a wrong count raises ValueError."""
    c = np.zeros(3) if center is None else np.asarray(center, dtype=np.float64).reshape(3)
    return _mat(to_world) @ transforms.translate(*c)


@converter(inverse=mitsuba_sphere_to_world)
def world_to_mitsuba_sphere(to_world: Any, *_: Any) -> np.ndarray:
    """Canonical sphere transform written as Mitsuba's toWorld (the centre stays at the origin).

    Domain: a 4x4 to_world (None is the identity), returned unchanged: exact."""
    return _mat(to_world)


@converter(inverse="common.shape.disk_to_mitsuba")
def mitsuba_disk(to_world: Any) -> tuple:
    """Mitsuba's unit disk at z = 0: canonical (to_world, radius 1, height 0) (Mitsuba src/shapes/disk.cpp).

    Domain: a 4x4 toWorld (None is the identity): (to_world, 1, 0), exact; round trip exact."""
    return (_mat(to_world), 1.0, 0.0)


@converter(inverse=mitsuba_disk)
def disk_to_mitsuba(to_world: Any, radius: Any = 1.0, height: Any = 0.0) -> np.ndarray:
    """A disk of radius r at height h as Mitsuba's unit disk: to_world . T(0,0,h) . S(r,r,1).

    Domain: a 4x4 to_world (None: identity), radius (None: 1) and height (None: 0): to_world . T(0, 0, h) . S(r, r,
    1), exact to rounding; radius 0 gives a disk of no area (a singular toWorld), passed as it is."""
    r = 1.0 if radius is None else float(radius)
    h = 0.0 if height is None else float(height)
    return _mat(to_world) @ transforms.translate(0, 0, h) @ transforms.scale(r, r, 1.0)


@converter(inverse="common.shape.cylinder_p0")
def mitsuba_cylinder(p0: Any, p1: Any, to_world: Any) -> tuple:
    """Mitsuba cylinder p0 -> p1 as canonical (to_world, z_min 0, z_max |p1 - p0|) along local +z.

    Domain: p0, p1 (None: origin, +z) distinct finite points and toWorld (None: identity): a frame along p1 - p0 and
    z range [0, |p1 - p0|], exact to rounding (the frame maps (0, 0, z_max) to p1 within 1e-9 of the magnitudes); p0
    = p1 (a NaN frame in Mitsuba) puts p1 1e-12 x max(1, |p0|) above p0 along +z, reported."""
    a = np.zeros(3) if p0 is None else np.asarray(p0, dtype=np.float64).reshape(3)
    b = np.array([0.0, 0.0, 1.0]) if p1 is None else np.asarray(p1, dtype=np.float64).reshape(3)
    d = b - a
    length = float(np.linalg.norm(d))
    if length == 0.0:
        # Mitsuba divides p1 - p0 by its length (src/shapes/cylinder.cpp, 0.6 and 3): a NaN frame.
        length = _min_height(a)
        b = a + np.array([0.0, 0.0, length])
        frame = transforms.look_at_to_world(a, b, _perp(np.array([0.0, 0.0, 1.0])))
        return Approx((_mat(to_world) @ frame, 0.0, length),
                      f"cylinder p0 and p1 coincide (Mitsuba's frame (p1 - p0)/|p1 - p0| is NaN); p1 set "
                      f"{length:.3g} above p0 along +z, Mitsuba's default axis")
    frame = transforms.look_at_to_world(a, b, _perp(d / length))
    return (_mat(to_world) @ frame, 0.0, length)


def _min_height(p: Any) -> float:
    """The height a degenerate cylinder is given: 1e-12 of its position's magnitude (at least 1e-12), so that
    the two end points still differ after rounding."""
    return 1e-12 * max(1.0, float(np.max(np.abs(np.asarray(p, dtype=np.float64)))))


def _perp(d: np.ndarray) -> np.ndarray:
    a = np.array([1.0, 0.0, 0.0]) if abs(d[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    return np.cross(d, a)


@converter(inverse=mitsuba_cylinder)
def cylinder_p0(to_world: Any, z_min: Any, z_max: Any, *_: Any) -> list:
    """Canonical cylinder z range -> Mitsuba p0 = (0, 0, z_min) in the written toWorld frame.

    Domain: finite z_min != z_max: (0, 0, z_min), exact (round trip with common.shape.mitsuba_cylinder: the frame maps (0,
    0, z_max) to p1 within 1e-9 of the magnitudes); z_min = z_max (zero height) moves p0 1e-12 x max(1, |z|) below,
    reported, since Mitsuba's cylinder frame (p1 - p0)/|p1 - p0| would be NaN."""
    lo, hi = float(z_min), float(z_max if z_max is not None else 1.0)
    if lo == hi:
        h = _min_height(lo)
        return Approx([0.0, 0.0, lo - h], f"a cylinder of zero height (z_min = z_max = {lo:g}) is written with "
                                          f"p0 {h:.3g} below p1: Mitsuba's cylinder frame (p1 - p0)/|p1 - p0| "
                                          "would be NaN")
    return [0.0, 0.0, lo]


@converter(inverse="common.shape.cylinder_p1")
def cylinder_p1(z_max: Any, *_: Any) -> list:
    """Canonical cylinder z_max -> Mitsuba p1 = (0, 0, z_max).

    Domain: a finite z_max: (0, 0, z_max), exact."""
    return [0.0, 0.0, float(z_max)]


@converter(inverse="common.shape.position_to_mitsuba")
def mitsuba_point_position(position: Any, to_world: Any = None) -> list:
    """Mitsuba point light: `position`, or toWorld applied to the origin (Mitsuba src/emitters/point.cpp).

    Domain: a position 3-vector (None: origin) and toWorld (None: identity): the transformed point, exact to
    rounding; a projective toWorld sending it to infinity (w = 0) uses its affine part, reported."""
    p = np.zeros(3) if position is None else np.asarray(position, dtype=np.float64).reshape(3)
    h = _mat(to_world) @ np.append(p, 1.0)
    if h[3] == 0 or not np.all(np.isfinite(h)):
        return Approx((_mat(to_world)[:3, :3] @ p + _mat(to_world)[:3, 3]).tolist(),
                      "a projective toWorld sends the point light to infinity; its affine part was used")
    return (h[:3] / h[3]).tolist()


@converter(inverse=mitsuba_point_position)
def position_to_mitsuba(position: Any, *_: Any) -> list:
    """Canonical position written as Mitsuba's `position`.

    Domain: a 3-vector, exact (round trip exact); a wrong count raises ValueError."""
    return [float(x) for x in np.asarray(position, dtype=np.float64).reshape(3)]


@converter(inverse="common.shape.direction_to_mitsuba")
def mitsuba_direction(direction: Any, to_world: Any = None) -> list:
    """Mitsuba directional `direction`, or toWorld's +z (Mitsuba src/emitters/directional.cpp): the direction light travels.

    Domain: a direction 3-vector (None: toWorld's +z) through toWorld's 3x3, normalised to 1e-15; a zero result
    (which Mitsuba normalises to NaN) becomes the default +z, reported; a wrong count raises ValueError."""
    if direction is None:
        d = _mat(to_world)[:3, 2]
    else:
        d = _mat(to_world)[:3, :3] @ np.asarray(direction, dtype=np.float64).reshape(3)
    big = float(np.max(np.abs(d)))
    if big == 0 or not math.isfinite(big):
        return Approx([0.0, 0.0, 1.0], "directional light direction has zero length (Mitsuba normalises it to "
                                       "NaN, src/emitters/directional.cpp); the default +z used")
    d = d / big  # a direction of 1e-300 would underflow in the norm
    return (d / np.linalg.norm(d)).tolist()


@converter(inverse=mitsuba_direction)
def direction_to_mitsuba(direction: Any, *_: Any) -> list:
    """Canonical direction written as Mitsuba's `direction`.

    Domain: a nonzero 3-vector, exact (round trip with common.shape.mitsuba_direction: the unit vector to rounding); the
    zero vector, which Mitsuba normalises to NaN (src/emitters/directional.cpp), becomes +z, reported; a wrong count
    of values raises ValueError."""
    d = [float(x) for x in np.asarray(direction, dtype=np.float64).reshape(3)]
    if not any(d):
        return Approx([0.0, 0.0, 1.0], "directional light direction has zero length (Mitsuba normalises it to "
                                       "NaN, src/emitters/directional.cpp); the default +z written")
    return d


@converter(inverse="common.shape.pbrt_mesh_orientation")
def pbrt_mesh_orientation(reverse: Any, ctm: Any = None, normals: Any = None) -> bool:
    """pbrt-v3 flips a triangle's winding normal when ReverseOrientation XOR the transform mirrors,
    unless the mesh has N (then N decides); Mitsuba and the canonical tree use the world winding
    (pbrt-v3 src/shapes/triangle.cpp Triangle::Intersect). Its own inverse.

    Domain: ReverseOrientation (bool), the CTM (4x4 or None) and the mesh's N (array or None): a bool, exact; its
    own inverse."""
    mirrored = ctm is not None and transforms.det(np.asarray(ctm, dtype=np.float64)[:3, :3]) < 0
    has_n = normals is not None and np.size(normals) > 0
    return bool(reverse) ^ (mirrored and not has_n)


def ply_has_normals(path: Any) -> bool:
    """Whether a PLY file declares vertex normals (nx), read from its header only; a PLY the conversion has just
    generated is not read: its mesh says (meshes.generated_mesh; write_ply writes nx when it has normals)."""
    from ...meshes import generated_mesh

    name = str(path.get("file") if isinstance(path, dict) else path)
    mesh = generated_mesh(name)
    if mesh is not None:
        return mesh.normals is not None
    try:
        with open(name, "rb") as f:
            head = f.read(8192)
    except (OSError, TypeError):
        return False
    header = head.split(b"end_header", 1)[0]
    return any(line.split()[-1:] == [b"nx"] for line in header.splitlines() if line.startswith(b"property"))


@converter(inverse="common.shape.pbrt_ply_orientation")
def pbrt_ply_orientation(reverse: Any, ctm: Any = None, filename: Any = None) -> bool:
    """The pbrt-v3 mirrored-winding rule of common.shape.pbrt_mesh_orientation for a PLY file: its header tells
    whether it has normals. Its own inverse.

    Domain: as common.shape.pbrt_mesh_orientation with the normals read from the PLY header of `filename` (an unreadable
    file counts as having none); exact; its own inverse."""
    return pbrt_mesh_orientation(reverse, ctm, [1.0] if ply_has_normals(filename) else None)


@converter(inverse="common.shape.uv_origin_to_flip")
def flip_to_uv_origin(flip: Any) -> str:
    """Mitsuba obj `flipTexCoords` (default true: v -> 1 - v, Mitsuba src/shapes/obj.cpp) as the image origin the file's
    v refers to: flipping means the file's v = 0 is the image bottom (OBJ's convention).

    Domain: a bool (flipTexCoords): true -> "bottom", false -> "top"; exact."""
    return "bottom" if flip else "top"


@converter(inverse=flip_to_uv_origin)
def uv_origin_to_flip(origin: Any) -> bool:
    """A mesh file's uv origin as Mitsuba's flipTexCoords.

    Domain: the uv origins "top" (false) and "bottom" or anything else (true); exact."""
    return str(origin) != "top"
