"""Sampler and integrator fallbacks: a type a target lacks becomes the nearest it has, keeping the
parameters both share."""
from __future__ import annotations

from typing import Any, Callable

from .. import converter


@converter
def sampler_to_luxcore(e: dict, scene: dict) -> dict:
    """Any sampler -> LuxCore's SOBOL with the same samples per pixel.

    Domain: element fallback: any sampler element; its type becomes sobol and only sample_count is kept, every
    other parameter dropped."""
    e["type"] = "sobol"
    e["params"] = {k: v for k, v in e["params"].items() if k == "sample_count"}
    return e


@converter
def integrator_to_luxcore(e: dict, scene: dict) -> dict:
    """Any integrator -> LuxCore's path tracer (PATHCPU) with the same depth.

    Domain: element fallback: any integrator element; its type becomes path and only max_bounces and rr_depth
    are kept, every other parameter dropped."""
    e["type"] = "path"
    e["params"] = {k: v for k, v in e["params"].items() if k in ("max_bounces", "rr_depth")}
    return e


@converter
def direct_to_path_depth1(e: dict, scene: dict) -> dict:
    """A direct-lighting integrator -> a path tracer with max_bounces 1 (emission plus direct light), as pbrt-v4's
    --upgrade rewrites directlighting (parser.cpp); specular chains beyond the first bounce are lost.

    Domain: an integrator element (directlighting, or any type a rule names it for): becomes `path` with max_bounces
    1; hide_emitters is kept, every other parameter (strategy, light samples) dropped."""
    keep = {k: v for k, v in e["params"].items() if k in ("hide_emitters",)}
    keep["max_bounces"] = 1
    e["type"], e["params"] = "path", keep
    return e


SAMPLER_KEEP = ("sample_count",)


INTEGRATOR_KEEP = ("max_bounces", "rr_depth", "hide_emitters")


def _retype(name: str, new_type: str, keep: tuple[str, ...]) -> Callable[[dict, dict], dict]:
    """The fallback `name` that turns an element into `new_type`, keeping the parameters `keep`."""
    def fn(e: dict, scene: dict) -> dict:
        e["type"] = new_type
        e["params"] = {k: v for k, v in e["params"].items() if k in keep}
        return e
    fn.__name__ = fn.__qualname__ = name
    fn.__doc__ = (f"An element of a type the target lacks -> `{new_type}`, keeping {', '.join(keep)}.\n\n"
                  f"Domain: any {'sampler' if keep == SAMPLER_KEEP else 'integrator'} element: becomes {new_type} "
                  f"with {', '.join(keep)} kept as they are; every other parameter is dropped.")
    return fn


sampler_to_halton = converter(_retype("sampler_to_halton", "halton", SAMPLER_KEEP))


sampler_to_lowdiscrepancy = converter(_retype("sampler_to_lowdiscrepancy", "lowdiscrepancy", SAMPLER_KEEP))


sampler_to_independent = converter(_retype("sampler_to_independent", "independent", SAMPLER_KEEP))


integrator_to_path = converter(_retype("integrator_to_path", "path", INTEGRATOR_KEEP))


integrator_to_volpath = converter(_retype("integrator_to_volpath", "volpath", INTEGRATOR_KEEP))


integrator_to_direct = converter(_retype("integrator_to_direct", "direct", ("hide_emitters",)))


integrator_to_mlt = converter(_retype("integrator_to_mlt", "mlt", ("max_bounces",)))


integrator_to_sppm = converter(_retype("integrator_to_sppm", "sppm", ("max_bounces",)))


integrator_to_bdpt = converter(_retype("integrator_to_bdpt", "bdpt", ("max_bounces", "rr_depth")))


def _count(v: Any, default: int = 4) -> int:
    try:
        return max(1, int(v))
    except (TypeError, ValueError, OverflowError):
        return default


def _power_of_four(n: int) -> bool:
    return n >= 4 and n & (n - 1) == 0 and (n.bit_length() - 1) % 2 == 0


@converter
def sampler_to_mitsuba3(e: dict, scene: dict) -> tuple[dict, str]:
    """A quasi-random sampler Mitsuba 3 lacks (halton, hammersley, sobol, ...) -> its ldsampler
    when the sample count is a power of four, which ldsampler keeps (it rounds any other count
    up to one: 8 -> 16; src/samplers/ldsampler.cpp); else the independent sampler,
    which keeps the count.

    Domain: any sampler element (sample_count; a non-number read as 4, a fraction truncated, below 1 raised to
    1): ldsampler when the count is a power of four, else independent, the count kept; every other parameter dropped."""
    n = _count(e["params"].get("sample_count"))
    kind = "lowdiscrepancy" if _power_of_four(n) else "independent"
    e = {"class": "sampler", "type": kind, "params": {"sample_count": n}, "loc": e.get("loc")}
    return e, f"{n} samples per pixel kept"


@converter
def integrator_to_mitsuba3(e: dict, scene: dict) -> tuple[dict, str]:
    """An integrator Mitsuba 3 lacks (bdpt, mlt, pssmlt, erpt, sppm, photon mapping, ...) -> the
    unidirectional path tracer, `volpath` when the scene has participating media (only volpath
    renders them; src/integrators/volpath.cpp), with the same depth. Converged images agree; noise does not.

    Domain: any integrator element: path (volpath when the scene has media) with max_bounces, rr_depth, hide_emitters
    kept; every other parameter dropped."""
    p = e["params"]
    keep = {k: p[k] for k in ("max_bounces", "rr_depth", "hide_emitters") if k in p}
    kind = "volpath" if scene.get("media") else "path"
    return {"class": "integrator", "type": kind, "params": keep, "loc": e.get("loc")}, \
        "media present" if kind == "volpath" else "no media"
