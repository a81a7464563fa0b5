"""Applying a rule table's fallbacks: the step the exporter and the passes share.

A canonical element the target has no rule for goes through the fallback its table names for the element's type
(`fallbacks:` in rules/<format>*.yaml: a canonical-to-canonical converter and the reason). `apply` runs one, writes
the files it asks for (transpiler/generated.py) and reports it, so that an element converted in a pass
(transpiler/passes.py: tessellation, mesh files, environment map resampling, texture baking) and one converted by
the exporter read the same in the report.
"""
from __future__ import annotations

from .. import canonical, converters, generated
from ..errors import ConversionError, Loc, MissingAsset
from ..meshio.mesh import MeshError
from ..report import Report
from .steps import Steps
from .tables import LineDict


def apply(fb: LineDict, e: dict, scene: dict, report: Report, steps: Steps, stage: str = "export") -> dict | None:
    """Run the fallback `fb` on element `e` and report it: the new element, or None when `e` is gone (merged
    into another element, or dropped for a missing asset under `--missing-assets warn`), reported either way.

    `scene` is the canonical tree the fallback may look into (and whose `options` hold the conversion knobs);
    `steps` times and caches the expensive ones (engine/steps.py); `stage` is the report's stage ("pass" when a
    pass runs it)."""
    conv = converters.get(fb["converter"])
    before = canonical.describe(e)
    try:
        result = steps.run(conv.name, conv.func, e, scene, before)
    except MeshError as exc:  # a mesh file import did not read (transpiler.meshes.check_file reads the rest)
        raise ConversionError(f"{before}: {exc}", Loc.of_element(e)) from None
    except (ValueError, ArithmeticError) as exc:  # outside the fallback's domain (a sphere of radius 0)
        raise ConversionError(f"{before}: {conv.name}: {exc}", Loc.of_element(e)) from None
    except MissingAsset as exc:
        if scene["options"].get("missing_assets") != "warn":
            exc.loc = exc.loc or Loc.of_element(e)
            raise
        report.add(stage, before, "dropped", reason=f"{exc.message}; {e['class']} dropped", source=e.get("loc"))
        return None
    # A fallback may say what it did in figures (a tessellation's deviation): (element, detail), and
    # whether this time it was exact: (element, detail, exact) (an environment map only linearised).
    new, detail = result[:2] if isinstance(result, tuple) else (result, None)
    new = generated.fulfil_element(new)  # the files it asked for, written before any rule reads them
    exact = result[2] if isinstance(result, tuple) and len(result) > 2 else fb.get("exact")
    extra = f"; {detail}" if detail else ""
    knobs = scene["options"].get("accuracy_knobs") or {}
    if fb.get("accuracy"):  # the knob values this approximation used (transpiler/accuracy.py)
        extra += "; " + ", ".join(f"{k}={knobs.get(k, 'default') if knobs.get(k) is not None else 'source'}"
                                  for k in fb["accuracy"])
    if new is None:  # merged into another element (a sun into the sky of the same sunsky)
        report.add(stage, before, "approximated", converter=conv.name,
                   reason=f"{fb['reason']} (merged{extra})", source=e.get("loc"))
        return None
    report.add(stage, before, "converted" if exact else "approximated", converter=conv.name,
               reason=f"{fb['reason']} (now {new['type']}{extra})", source=new.get("loc"))
    return new


def ref_types(e: dict, materials: dict) -> dict[str, str]:
    """`<param>_type` for each parameter of e that names a material: that material's canonical type (rule
    conditions see it: pbrt-v4's mix cannot hold an interface)."""
    out = {}
    for pname, v in e["params"].items():
        if isinstance(v, dict) and "ref" in v and v["ref"] in materials:
            out[f"{pname}_type"] = materials[v["ref"]]["type"]
    return out
