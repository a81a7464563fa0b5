"""Small scenes written by tests: a world block (or XML body) wrapped into a whole file and loaded."""
from __future__ import annotations

import transpiler


def v4(tmp_path, world: str) -> transpiler.Scene:
    """A pbrt-v4 file: a 16x16 rgb film, a perspective camera, then `world` (v4 needs no WorldEnd)."""
    p = tmp_path / "in.pbrt"
    p.write_text('Film "rgb" "integer xresolution" [ 16 ] "integer yresolution" [ 16 ]\nCamera "perspective"\n'
                 "WorldBegin\n" + world + "\n")
    return transpiler.load(p, "pbrt-v4")


def v3(tmp_path, world: str) -> transpiler.Scene:
    """A pbrt-v3 file holding only `world`."""
    p = tmp_path / "in3.pbrt"
    p.write_text("WorldBegin\n" + world + "\nWorldEnd\n")
    return transpiler.load(p, "pbrt-v3")


def mitsuba(tmp_path, body: str) -> transpiler.Scene:
    """A Mitsuba 0.6 file holding `body`."""
    p = tmp_path / "in.xml"
    p.write_text(f'<scene version="0.6.0">\n{body}\n</scene>\n')
    return transpiler.load(p)


def camera(tree: dict) -> tuple:
    """A canonical camera's (eye, view direction, up, fov): the columns of its to_world, then fov."""
    import numpy as np

    m = np.asarray(tree["camera"]["params"]["to_world"])
    return m[:3, 3], m[:3, 2], m[:3, 1], tree["camera"]["params"]["fov"]


def inner_type(tree: dict, mid: str) -> str:
    """The canonical type of a material under its twosided/bumpmap/mask wrappers."""
    while True:
        m = tree["materials"][mid]
        ref = m["params"].get("bsdf")
        if m["type"] in ("twosided", "bumpmap", "mask") and isinstance(ref, dict):
            mid = ref["ref"]
            continue
        return m["type"]


def inner(tree: dict, mid: str) -> dict:
    """The material element under its import wrappers (twosided, bumpmap)."""
    m = tree["materials"][mid]
    while m["type"] in ("twosided", "bumpmap"):
        m = tree["materials"][m["params"]["bsdf"]["ref"]]
    return m
