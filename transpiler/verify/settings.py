"""Render settings for a verification, chosen from what the scene contains (issue 6, item 3).

Every render uses a one-pixel box pixel filter (the adapters set it): the renderers apply wider filters
differently at the frame's edge (LuxCore importance-samples the filter across it, Mitsuba 3 splats inside
the film), which showed as differences along every edge that no conversion causes.

Both sides of a verification render with the same settings, stated once here in canonical terms
(`max_bounces` counts scattering events as pbrt's maxdepth does, docs/canonical.md section 5) and
converted to each renderer's own convention by the adapters. The scene decides what it needs: volumetric
transport only when it has media, and a path depth that grows with the specular chains its materials
can form, so a diffuse scene is not rendered with a glass scene's depth.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

#: Bounces for a scene of diffuse and glossy surfaces: direct light plus four indirect bounces, where the
#: Cornell box's remaining energy is below 1% of its image mean (the Bitterli reference uses the same).
BASE_BOUNCES = 5
#: Extra bounces per kind of specular interaction found: a ray through a glass object takes two
#: refractions to leave it, a mirror one reflection; two distinct kinds already form a chain.
SPECULAR_EXTRA = {"dielectric": 4, "thindielectric": 2, "conductor": 2}
#: Extra bounces when participating media scatter light (each scattering event counts as a bounce).
MEDIA_EXTRA = 4
MAX_BOUNCES = 16
DEFAULT_WIDTH = 64
#: Samples per pixel of each render for diffuse and glossy transport; the verdict's power comes from the
#: seeds: 8 renders per side give Welch's test about 14 degrees of freedom (compare.py), where 4 give 6.
DEFAULT_SPP = 32
DEFAULT_SEEDS = 8
#: More samples where paths are noisy: light reaching diffuse surfaces through smooth glass (caustics) and
#: scattering in media converge far slower than direct light, so their tiles would stay inconclusive.
SPP_FACTOR = {"dielectric": 4, "media": 2}
#: How far luminance and a colour channel (relative to the luminance where the channel is dimmer) may differ
#: when one side renders spectrally (pbrt-v4: an RGB reflectance or emitter becomes a sigmoid spectrum, Jakob &
#: Hanika 2019, src/pbrt/util/spectrum.h RGBAlbedoSpectrum / RGBIlluminantSpectrum) and the other multiplies RGB
#: triples (pbrt-v3, LuxCore): coloured light on coloured surfaces differs by design. Measured between pbrt-v3
#: and pbrt-v4 on the sample Cornell box (benchmarks/verify_pairs.md): the red wall's tiles -6.7% in luminance,
#: the green wall's red channel +10.5%; Mitsuba 3 shows the same between its scalar_rgb and scalar_spectral
#: renders of one file. A colour swap (a mirrored camera exchanging red and green walls) or a light of twice the
#: power still differs by far more.
SPECTRAL_LUMINANCE_TOLERANCE = 0.10
SPECTRAL_CHANNEL_TOLERANCE = 0.15
#: Material types whose lobes are perfectly specular when their roughness is zero (canonical section 6.3).
_SPECULAR_WHEN_SMOOTH = {"dielectric", "thindielectric", "conductor"}
#: Wrappers whose inner BSDFs carry the appearance.
_WRAPPER_SLOTS = ("bsdf", "bsdf_a", "bsdf_b", "bsdf_back", *(f"bsdf_{i}" for i in range(8)))


@dataclass(frozen=True)
class RenderSettings:
    """What every render of one verification uses."""

    width: int
    height: int
    spp: int
    seeds: int
    integrator: str  # "path" or "volpath"
    max_bounces: int
    reasons: list[str] = field(default_factory=list, compare=False)

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def parse_size(text: str) -> tuple[int, int | None]:
    """`64` or `64x48` -> (width, height or None); raises ValueError with the text on anything else."""
    parts = text.lower().split("x")
    try:
        values = [int(p) for p in parts]
    except ValueError:
        raise ValueError(f"--size takes W or WxH in pixels, got {text!r}") from None
    if len(values) not in (1, 2) or min(values) < 1 or max(values) > 4096:
        raise ValueError(f"--size takes W or WxH with 1 <= W, H <= 4096, got {text!r}")
    return values[0], values[1] if len(values) == 2 else None


def _smooth(params: dict[str, Any]) -> bool:
    """A material is specular when it has no roughness or an alpha of zero."""
    for name in ("alpha", "alpha_u", "alpha_v"):
        v = params.get(name)
        if isinstance(v, (int, float)) and v > 1e-3:
            return False
        if isinstance(v, dict):  # a roughness texture: rough somewhere
            return False
    return True


def _specular_kinds(tree: dict[str, Any]) -> set[str]:
    """The kinds of specular interaction the materials on the scene's shapes can make (a mirror is a conductor)."""
    materials = tree.get("materials", {})
    used = {s.get("material") for s in tree.get("shapes", [])} - {None}
    kinds: set[str] = set()
    seen: set[str] = set()
    stack = list(used)
    while stack:
        mid = stack.pop()
        if mid in seen or mid not in materials:
            continue
        seen.add(mid)
        m = materials[mid]
        params = m.get("params", {})
        for slot in _WRAPPER_SLOTS:
            ref = params.get(slot)
            if isinstance(ref, dict) and "ref" in ref:
                stack.append(ref["ref"])
        if m.get("type") in _SPECULAR_WHEN_SMOOTH and _smooth(params):
            kinds.add(m["type"])
    return kinds


def has_media(tree: dict[str, Any]) -> bool:
    """True when some shape or the camera points at a medium (an unused medium does not scatter)."""
    holders = [*tree.get("shapes", []), tree.get("camera") or {}]
    return any(h.get("interior") or h.get("exterior") for h in holders) and bool(tree.get("media"))


def choose(tree: dict[str, Any], *, width: int | None = None, height: int | None = None, spp: int | None = None,
           seeds: int | None = None) -> RenderSettings:
    """Settings for verifying the scene `tree` (canonical): size keeps the film's aspect ratio."""
    film = (tree.get("film") or {}).get("params", {})
    fw, fh = int(film.get("width", 0) or 0), int(film.get("height", 0) or 0)
    w = width or DEFAULT_WIDTH
    if height is None:
        height = max(1, round(w * fh / fw)) if fw > 0 and fh > 0 else w
    reasons = [f"{w}x{height} pixels" + (f" (the film's {fw}x{fh} aspect ratio)" if fw and fh else "")]
    media = has_media(tree)
    bounces = BASE_BOUNCES
    kinds = _specular_kinds(tree)
    for kind in sorted(kinds):
        bounces += SPECULAR_EXTRA[kind]
        reasons.append(f"+{SPECULAR_EXTRA[kind]} bounces for smooth {kind} materials (specular chains)")
    if media:
        bounces += MEDIA_EXTRA
        reasons.append(f"volumetric path tracing and +{MEDIA_EXTRA} bounces: the scene has participating media")
    bounces = min(bounces, MAX_BOUNCES)
    reasons.insert(1, f"{bounces} bounces ({BASE_BOUNCES} for diffuse and glossy transport)")
    if spp is None:
        spp = DEFAULT_SPP
        for what, factor in SPP_FACTOR.items():
            if what in kinds or (what == "media" and media):
                spp *= factor
                reasons.append(f"x{factor} samples per pixel for {'smooth glass (caustics)' if what != 'media' else 'media'}")
    return RenderSettings(width=w, height=height, spp=spp, seeds=seeds or DEFAULT_SEEDS,
                          integrator="volpath" if media else "path", max_bounces=bounces, reasons=reasons)
