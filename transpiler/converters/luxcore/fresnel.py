"""LuxCore `fresnel` textures (metal2's Fresnel term) as a canonical conductor's (eta, k), and back:
the format side of common/fresnel.py, which holds the texture forms, presets and files."""
from __future__ import annotations

from typing import Any

from ...native import Node, Param
from .. import Approx, Note, converter
from ..common.fresnel import (NEG_ETA_REASON, color_nk, dielectric_nk, eta_clamped, is_number, nk_file, node_value,
    rgb_nk, rgb_of, texture_type)
from .values import metal_preset


@converter(inverse="luxcore.fresnel.nk_to_luxcore")
def luxcore_nk(fresnel: Any) -> Any:
    """LuxCore metal2 `fresnel` (the fresnel texture's definition) -> (eta, k) (module docstring).

    Domain: a number (a dielectric IOR: eta = it, k = 0) or a fresnel texture node: fresnelcolor (kr a number,
    colour or {rgb} node, LuxCore's own n, k approximation of R clamped to [0, 0.999]; a textured kr is 0.5,
    reported), fresnelconst (n, k colours, exact; a negative n is clamped to 0, reported; k enters only as k^2),
    fresnelpreset (LuxCore's RGB values, exact), fresnelsopra/fresnelluxpop files (sampled spectra; a missing file
    is aluminium, reported); other types aluminium, reported. A non-node value, a textured fresnelconst colour, an
    unknown preset, a colour of other than 1 or 3 numbers, or an unreadable file raises ValueError. Round trip with
    nk_to_luxcore: n, k to 1e-12 relative."""
    if is_number(fresnel):
        eta, neg = eta_clamped(fresnel)
        return Approx(dielectric_nk(eta), NEG_ETA_REASON) if neg else dielectric_nk(eta)
    t = texture_type(fresnel)
    if t == "fresnelcolor":
        return color_nk(node_value(fresnel, "kr"))
    if t == "fresnelconst":
        n, nwhy = rgb_of(node_value(fresnel, "n"), 1.0)
        k, kwhy = rgb_of(node_value(fresnel, "k"), 1.0)
        if nwhy or kwhy:
            raise ValueError("fresnelconst n and k are colours, not textures (parsetextures.cpp GetColor)")
        n, neg = eta_clamped(n)
        return Approx(({"rgb": n}, {"rgb": k}), NEG_ETA_REASON) if neg else ({"rgb": n}, {"rgb": k})
    if t == "fresnelpreset":
        # LuxCore renders in RGB: it reduces its SOPRA table to RGB n, k with its own colour system
        # (fresnelpreset.cpp); those values, as pyluxcore 2.11.2 prints them, are what it renders.

        p = node_value(fresnel, "preset", "name")
        name = str(p.value if p is not None else "aluminium")
        return Note(metal_preset(name), f"LuxCore's {name} preset: its SOPRA table as the RGB n, k LuxCore renders "
                                        "(fresnelpreset.cpp)")
    if t in ("fresnelsopra", "fresnelluxpop"):
        p = node_value(fresnel, "file")
        default = "sopra.nk" if t == "fresnelsopra" else "luxpop.nk"
        return nk_file(fresnel, p.value if p is not None else default, t[7:], False)
    return Approx(({"named": "metal-Al-eta"}, {"named": "metal-Al-k"}),
                  f"the {t} fresnel texture (a dielectric dispersion model) is not converted; aluminium instead")


@converter(inverse=luxcore_nk)
def nk_to_luxcore(eta: Any, k: Any = None, textures: Any = None, *_: Any) -> Any:
    """Canonical (eta, k) -> the LuxCore fresnel texture for metal2: fresnelconst with RGB n, k (named and sampled
    spectra reduced to RGB). Not fresnelpreset for the named metals: LuxCore's SOPRA tables differ from the
    canonical (Mitsuba) spectra of the same metals by up to 10% in normal reflectance (gold, blue channel).

    Domain: finite eta and k as numbers, rgb, named or sampled spectra (the spectra reduced to RGB, reported):
    fresnelconst with RGB n, k, exact for numbers and rgb; a negative eta is clamped to 0, reported. A textured eta
    or k, which fresnelconst cannot take (parsetextures.cpp GetColor), is the mean colour of its texture given the
    scene's `textures` (common.texture.texture_mean), reported; without them, or non-finite, it raises ValueError.
    Round trip with luxcore_nk: 1e-12 relative."""
    n, kk, nwhy, kwhy = rgb_nk(eta, k, "fresnelconst", textures if isinstance(textures, dict) else None)
    node = Node("texture", "fresnelconst", {"n": Param("spectrum", {"rgb": [float(x) for x in n]}),
                                            "k": Param("spectrum", {"rgb": [float(x) for x in kk]})})
    why = "; ".join(w for w in (nwhy, kwhy) if w)
    return Approx(node, why) if why else node
