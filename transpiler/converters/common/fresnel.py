"""Fresnel (complex IOR) textures of LuxRender 1.x and LuxCore as a canonical conductor's eta and k.

Both renderers give metal2 its Fresnel term through a `fresnel` texture (Lux materials/metal2.cpp, LuxCore
src/slg/materials/metal2.cpp). The reader hands the texture's definition (a native Node) to these converters as the value of metal2's
`fresnel` parameter; they return (eta, k):

* fresnelcolor (LuxCore `kr`, Lux `Kr`, default 0.5): LuxCore's and Lux's own approximation of a complex IOR
  from a reflection colour R (clamped to [0, 0.999]): n = (1 + sqrt R) / (1 - sqrt R), k = 2 sqrt(R / (1 - R))
  (LuxCore src/slg/textures/fresnel/fresneltexture.cpp ApproxN/ApproxK, used by fresnelcolor.cpp Evaluate;
  Lux core/reflection/fresnel.cpp FresnelApproxEta/FresnelApproxK, textures/fresnelcolor.h).
* fresnelconst (LuxCore `n`, `k`, defaults 1 1; src/slg/scene/parsetextures.cpp): eta = n, k = k.
* Lux `constant` fresnel (`value`, default 1) and a bare number: a dielectric Fresnel of IOR value, i.e. eta =
  value, k = 0 (Lux textures/constant.h ConstantFresnelTexture); Lux metal2's default fresnel is 5
  (materials/metal2.cpp).
* Lux 1.x `preset` (`name`): aluminium, silver, gold, copper -> the canonical named spectra metal-Al/Ag/Au/Cu
  (Lux renders spectrally from SOPRA tables of these metals, textures/tabulatedfresnel.cpp; the canonical spectra
  are Mitsuba's data/ior files of the same metals, as for Lux's `metal` presets); amorphous carbon, which the
  canonical tree does not name, as LuxCore's RGB reduction (below). LuxCore `fresnelpreset` (`preset` or
  `name`): LuxCore renders in RGB and reduces the same tables to RGB n, k with its own colour system
  (src/slg/textures/fresnel/fresnelpreset.cpp), so the import takes those RGB values (as pyluxcore 2.11.2
  prints them, as for metal2's `preset`): exact, and they differ from the RGB of the named spectra by up to 10% in normal reflectance.
* fresnelsopra / fresnelluxpop (LuxCore `file`), Lux sopra / luxpop / fresnelname (`filename`): the nk data file
  read into sampled spectra (SOPRA: a header `unit first last count` then count+1 lines of n k on an even grid of
  eV, um, 1/cm or nm; LuxPop: lines `wavelength_angstrom n k`, `;` comments; fresnelsopra.cpp,
  fresnelluxpop.cpp, Lux tabulatedfresnel.cpp). Lux's fresnelname tries SOPRA, LuxPop, then the preset name.

On export the inverse converters build the native fresnel texture a metal2 needs (a Node, which the exporter
defines next to the material): LuxCore fresnelconst with RGB n and k (named spectra reduced to RGB); Lux 1.x
`preset` for the named Al/Ag/Au/Cu spectra, `constant` for a dielectric IOR (k 0), else fresnelcolor whose Kr gives
the conductor's normal-incidence reflectance back through Lux's approximation (Lux 1.x has no n, k constant).
"""
from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import numpy as np

from ...native import Node, Param
from .. import Approx, Note
from .color import spectrum_to_rgb
from .spectrum import conductor_rgb
from .texture import texture_mean


_PRESETS = {"aluminium": "Al", "aluminum": "Al", "silver": "Ag", "gold": "Au", "copper": "Cu"}


# LuxCore's RGB reduction of its amorphous carbon table (fresnelpreset.cpp, as pyluxcore 2.11.2 prints it).
_CARBON = ([2.4502, 2.3509, 2.1683], [0.7292, 0.8435, 0.8963])


_NUM = r"(\d*\.?\d+(?:[eE][-+]?\d+)?)"


_SOPRA_HEADER = re.compile(r"(\d+)[^.\d]+" + _NUM + r"[^.\d]+" + _NUM + r"[^.\d]+(\d+)")


_PAIR = re.compile(_NUM + r"[^.\d]+" + _NUM)


_TRIPLE = re.compile(_NUM + r"\s+" + _NUM + r"\s+" + _NUM)


_HC_EV_NM = 4.13566733e-15 * 299792458.0 * 1e9  # lambda [nm] = hc / E [eV] (fresnelsopra.cpp eVtolambda)


def approx_nk(R: Any) -> tuple[list[float], list[float]]:
    """LuxCore/Lux FresnelApproxN/K of a reflection colour: R clamped to [0, 0.999],
    n = (1 + sqrt R) / (1 - sqrt R), k = 2 sqrt(R / (1 - R)) (fresneltexture.cpp; Lux fresnel.cpp)."""
    r = np.clip(np.asarray(R, dtype=np.float64).reshape(-1), 0.0, 0.999)
    if r.size == 1:
        r = np.repeat(r, 3)
    s = np.sqrt(r)
    return [float(x) for x in (1 + s) / (1 - s)], [float(x) for x in 2 * np.sqrt(r / (1 - r))]


def node_value(node: Node, *names: str) -> Any:
    for n in names:
        if n in node.params:
            return node.params[n]
    return None


def rgb_of(p: Param | None, default: float) -> tuple[list[float] | None, str | None]:
    """A colour parameter of a fresnel texture as 3 numbers; a texture reference is not evaluated."""
    if p is None:
        return [default] * 3, None
    v = p.value
    if isinstance(v, dict) and "rgb" in v:  # the colour node the exporters write ({"rgb": [r, g, b]})
        v = v["rgb"]
    if p.type in ("texture", "node", "ref") or isinstance(v, (str, dict)):
        return None, f"its colour is a texture ({p.value}), which is not evaluated"
    try:
        a = np.asarray(v, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise ValueError(f"a fresnel texture colour must be numbers, got {p.value!r}") from None
    if a.size == 1:
        a = np.repeat(a, 3)
    if a.size != 3 or not np.all(np.isfinite(a)):
        raise ValueError(f"a fresnel texture colour takes 1 or 3 numbers, got {a.size}")
    return [float(x) for x in a], None


def _find(name: str, node: Node) -> Path | None:
    p = Path(name)
    if p.is_absolute():
        return p if p.is_file() else None
    here = Path(node.loc.file).resolve().parent if node.loc is not None and node.loc.file else Path.cwd()
    for base in [here, *list(here.parents)[:3]]:
        if (base / p).is_file():
            return base / p
    return None


def read_sopra(path: Path) -> tuple[list, list]:
    """A SOPRA .nk file -> (eta, k) as [[nm, v], ...], wavelength ascending (fresnelsopra.cpp)."""
    lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    m = _SOPRA_HEADER.search(lines[0]) if lines else None
    if m is None:
        raise ValueError(f"{path}: bad SOPRA header")
    unit, a, b, count = m.group(1), float(m.group(2)), float(m.group(3)), int(m.group(4))
    to_nm = {"1": lambda x: _HC_EV_NM / x, "2": lambda x: x * 1000.0, "3": lambda x: 1e7 / x, "4": lambda x: x}
    if unit not in to_nm:
        raise ValueError(f"{path}: unknown SOPRA unit code {unit!r}")
    first, last = (b, a) if unit in ("1", "3") else (a, b)
    delta = (last - first) / count
    rows = []
    for i, line in zip(range(count, -1, -1), lines[1:]):
        pm = _PAIR.search(line)
        if pm is None:
            raise ValueError(f"{path}: unparseable SOPRA data line {count - i + 1}")
        rows.append((to_nm[unit](first + delta * i), float(pm.group(1)), float(pm.group(2))))
    if len(rows) != count + 1:
        raise ValueError(f"{path}: {count + 1} SOPRA data lines expected, found {len(rows)}")
    rows.sort()
    return [[w, n] for w, n, _ in rows], [[w, k] for w, _, k in rows]


def read_luxpop(path: Path) -> tuple[list, list]:
    """A LuxPop .nk file (lines `angstrom n k`, `;` comments) -> (eta, k) as [[nm, v], ...] (fresnelluxpop.cpp)."""
    rows = []
    for line in path.read_text(encoding="utf-8", errors="replace").splitlines():
        if not line.strip() or line.startswith(";"):
            continue
        m = _TRIPLE.search(line)
        if m is None:
            raise ValueError(f"{path}: unparseable LuxPop line {line[:40]!r}")
        rows.append((float(m.group(1)) * 0.1, float(m.group(2)), float(m.group(3))))
    if not rows:
        raise ValueError(f"{path}: no LuxPop data")
    rows.sort()
    return [[w, n] for w, n, _ in rows], [[w, k] for w, _, k in rows]


def preset_nk(name: Any, lux1: bool) -> Any:
    key = str(name).strip().lower()
    if key in _PRESETS:
        sym = _PRESETS[key]
        return {"named": f"metal-{sym}-eta"}, {"named": f"metal-{sym}-k"}
    if key == "amorphous carbon":
        return Approx(({"rgb": list(_CARBON[0])}, {"rgb": list(_CARBON[1])}),
                      "amorphous carbon has no canonical named spectrum; LuxCore's RGB reduction of it (fresnelpreset.cpp)")
    if lux1:  # Lux 1.x warns and uses aluminium (textures/tabulatedfresnel.cpp FresnelPreset)
        return Approx(({"named": "metal-Al-eta"}, {"named": "metal-Al-k"}),
                      f"unknown fresnel preset {name!r}: aluminium, as Lux uses")
    raise ValueError(f"unknown fresnel preset {name!r} (LuxCore knows aluminium, silver, gold, copper, amorphous carbon)")


def nk_file(node: Node, name: Any, kind: str, lux1: bool) -> Any:
    """sopra / luxpop / fresnelname data -> sampled spectra; a missing file as the renderer's fallback."""
    path = _find(str(name), node)
    if path is None:
        if lux1 and kind == "fresnelname":
            return preset_nk(name, True)
        if lux1:  # Lux logs the error and the metal2 has no fresnel: aluminium stands in
            return Approx(({"named": "metal-Al-eta"}, {"named": "metal-Al-k"}),
                          f"the nk file {name!r} was not found; aluminium instead")
        return Approx(({"named": "metal-Al-eta"}, {"named": "metal-Al-k"}),
                      f"the nk file {name!r} was not found (LuxCore refuses the scene); aluminium instead")
    readers = {"sopra": [read_sopra], "luxpop": [read_luxpop], "fresnelname": [read_sopra, read_luxpop]}[kind]
    for read in readers:
        try:
            eta, k = read(path)
        except (ValueError, IndexError):
            continue
        return {"spectrum": eta}, {"spectrum": k}
    if kind == "fresnelname":
        return preset_nk(name, True)
    raise ValueError(f"{path}: not a readable {kind} nk file")


def _with_reason(result: Any, reason: str) -> Approx:
    value, why = (result.value, result.reason) if isinstance(result, Approx) else (result, None)
    return Approx(value, f"{why}; {reason}" if why else reason)


NEG_ETA_REASON = "a negative eta (no refractive index is) clamped to 0, a perfect mirror at normal incidence"


def eta_clamped(eta: Any) -> tuple[Any, bool]:
    """eta (a number or a list) with negative components raised to 0, and whether any was."""
    if isinstance(eta, (list, tuple, np.ndarray)):
        a = np.asarray(eta, dtype=np.float64)
        return [float(x) for x in np.maximum(a, 0.0)], bool(np.any(a < 0))
    if not math.isfinite(float(eta)):
        raise ValueError(f"a fresnel IOR must be finite, got {eta!r}")
    return max(float(eta), 0.0), float(eta) < 0


def color_nk(p: Param | None) -> Any:
    rgb, why = rgb_of(p, 0.5)
    if rgb is None:
        rgb = [0.5] * 3
    eta, k = approx_nk(rgb)
    text = (f"fresnelcolor: eta = (1 + sqrt R) / (1 - sqrt R), k = 2 sqrt(R / (1 - R)) of R = "
            f"({rgb[0]:g}, {rgb[1]:g}, {rgb[2]:g}) clamped to [0, 0.999], the renderer's own approximation")
    out = ({"rgb": eta}, {"rgb": k})
    if why:
        return Approx(out, f"{text}; {why}, its default 0.5 is used")
    return Note(out, text)


def is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def dielectric_nk(eta: float) -> tuple[dict, dict]:
    """A real IOR as (eta, k): k = 0."""
    return {"rgb": [eta] * 3}, {"rgb": [0.0] * 3}


def texture_type(fresnel: Any) -> str:
    if not isinstance(fresnel, Node):
        raise ValueError(f"metal2 fresnel names no fresnel texture: {fresnel!r}")
    return fresnel.type


# -- export ----------------------------------------------------------------------------------------
def _reduced(v: Any, index: int, textures: dict | None = None) -> tuple[np.ndarray | None, str | None]:
    """A canonical eta or k as RGB numbers (named and sampled spectra reduced; a texture, when the scene's
    textures are given, by the mean colour it stands for: common.texture.texture_mean), or None for a texture."""
    if isinstance(v, dict) and "texture" in v:
        if textures is None:
            return None, None

        mean, what = texture_mean(v, textures)
        which = "k" if index else "eta"
        return np.asarray(mean, dtype=np.float64), (f"{which} is the texture {v['texture']!r}, which a fresnel texture "
                                                    f"cannot take: {what} ({', '.join(f'{x:.4g}' for x in mean)})")
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return np.full(3, float(v)), None
    if isinstance(v, dict) and "rgb" in v:
        return np.asarray(v["rgb"], dtype=np.float64), None
    if isinstance(v, dict) and "named" in v:
        pair = conductor_rgb(v["named"]).value
        return np.asarray(pair[index], dtype=np.float64), f"named {v['named']} reduced to RGB"
    if isinstance(v, dict) and "spectrum" in v:
        res = spectrum_to_rgb(v["spectrum"])
        return np.asarray(res.value, dtype=np.float64).reshape(-1)[:3], "sampled spectrum reduced to RGB"
    return None, None


def rgb_nk(eta: Any, k: Any, target: str, textures: dict | None = None
            ) -> tuple[np.ndarray, np.ndarray, str | None, str | None]:
    """A conductor's (eta, k) as RGB arrays with the reasons of their reduction; a textured one is the mean colour
    of its texture when the scene's `textures` are given (reported); a negative eta is clamped to 0 (reported in
    the eta reason); a textured one without `textures`, or a non-finite one, raises ValueError (no `target`)."""
    n, nwhy = _reduced(eta, 0, textures)
    kk, kwhy = _reduced(k if k is not None else 0.0, 1, textures)
    if n is None or kk is None:
        raise ValueError(f"a textured eta or k has no {target}")
    if not (np.all(np.isfinite(n)) and np.all(np.isfinite(kk))):
        raise ValueError(f"a conductor's eta and k must be finite, got {list(n)} and {list(kk)}")
    if np.any(n < 0):
        n, nwhy = np.maximum(n, 0.0), "; ".join(w for w in (nwhy, NEG_ETA_REASON) if w)
    return n, kk, nwhy, kwhy
