"""Texture fallbacks: textures a target lacks as constants or as the texture they wrap."""
from __future__ import annotations

from typing import Any

from .. import converter
from ..common.texture import representative


@converter
def texture_to_constant(e: dict, scene: dict) -> tuple[dict, str]:
    """A band or procedural texture the target lacks -> a constant of its representative value.

    Domain: element fallback for a band texture or a procedural one (fbm, windy, wrinkled, marble, dots, brick; any
    other type gives 0.5): a constant texture of representative()'s value (the band's mean over amount in [0, 1],
    the procedural's stated value), always an approximation, stated in the note."""
    value, what = representative(e, scene)
    if isinstance(value, list):
        value = value[0] if max(value) - min(value) < 1e-12 else {"rgb": value}
    return {"class": "texture", "type": "constant", "id": e.get("id"), "loc": e.get("loc"),
            "params": {"value": value}}, f"a constant: {what}"


@converter
def float_texture_as_spectrum(e: dict, scene: dict) -> tuple[dict, str]:
    """A float-only pbrt-v4 texture (fbm, wrinkled, windy: src/pbrt/textures.cpp has no spectrum version, "fbm:
    spectrum texture type unknown") used as a spectrum -> a spectrum `scale` of white by the float texture itself,
    which the exporter writes as float under the texture's name (the spectrum wrapper is `<name>-spectrum`).

    Domain: any canonical texture with an id: exact (a gray spectrum equal to the float value at every point)."""
    tid = e.get("id")
    out = {"class": "texture", "type": "scale", "params": {"value": 1.0, "scale": {"texture": tid}}, "id": tid}
    if e.get("loc"):
        out["loc"] = e["loc"]
    return out, f"a gray spectrum of the float {e['type']} texture"


@converter
def scale_texture_to_inner(e: dict, scene: dict) -> tuple[dict, str]:
    """A `scale` texture (value x scale, either of them a texture) -> the texture operand, with the
    other operand, when it is a number, folded into that texture's own `scale` (a bitmap's value
    multiplier), for targets without a scale texture (Mitsuba 3: none in src/textures). Whether the
    target applies that multiplier is its rule's to say; a product of two textures keeps the first.

    Domain: a scale texture (value, scale: numbers, gray rgb or texture refs): two numbers give a constant texture of
    their product; one texture gets the number folded into its own scale; a second texture or a coloured factor is
    dropped (stated in the detail)."""
    p = e["params"]
    textures = scene.get("textures", {})

    def gray(v: Any) -> Any:  # a gray colour is its number (docs/canonical.md 3)
        if isinstance(v, dict) and "rgb" in v and len(set(float(c) for c in v["rgb"])) == 1:
            return float(v["rgb"][0])
        return v
    operands = [gray(p.get("value", 1.0)), gray(p.get("scale", 1.0))]
    tex = [textures.get(v["texture"]) for v in operands if isinstance(v, dict) and "texture" in v]
    tex = [t for t in tex if t is not None]
    numbers = [float(v) for v in operands if isinstance(v, (int, float)) and not isinstance(v, bool)]
    if not tex:
        value = numbers[0] * numbers[1] if len(numbers) == 2 else (numbers[0] if numbers else 1.0)
        return {"class": "texture", "type": "constant", "id": e.get("id"), "loc": e.get("loc"),
                "params": {"value": value}}, f"a constant {value:g}"
    inner = tex[0]
    factor = numbers[0] if numbers else 1.0
    out = {**inner, "id": e.get("id"), "loc": e.get("loc"), "params": dict(inner["params"])}
    s = out["params"].get("scale", 1.0)
    out["params"]["scale"] = (float(s) if isinstance(s, (int, float)) else 1.0) * factor
    lost = "; the second texture of the product is lost" if len(tex) > 1 else ""
    others = [v for v in operands if not (isinstance(v, dict) and "texture" in v)
              and not (isinstance(v, (int, float)) and not isinstance(v, bool))]
    if others:
        lost += f"; the colour factor {others[0]} is lost"
    return out, f"the {inner['type']} texture with its scale x {factor:g}{lost}"
