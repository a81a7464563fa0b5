"""Resampling of an environment map into the parameterisation a
target reads: lat-long (pbrt-v3, Mitsuba 0.6 and 3) or pbrt-v4's square
equal-area octahedral map.

The canonical `envmap` keeps its image in the parameterisation it was read in and
says which in the param `mapping` ("latlong", the default when absent, or
"equal_area"; docs/canonical.md). A rule table exports only the mapping its format
reads (`export_when`) and names a fallback of fallbacks/lights.py for the others, which calls these. The light
transform is not touched: pbrt-v3's lat-long and pbrt-v4's equal-area map use the
same light space (transpiler/equal_area.py; pbrt-v4 src/pbrt/cmd/imgtool.cpp
makeequiarea; checked by rendering: docs/canonical.md section 9), and the
canonical frame relates to both by the same matrix.

A map with a canonical `gamma` (LuxCore's and LuxRender 1.x's power law, radiance = texel^gamma) goes
through the same fallbacks for targets that cannot state a gamma (export_when `not has_gamma`): its
texels are raised to the gamma, before any resampling, and the result has no gamma.

The resampled map is asked for as a float32 RGB EXR in the generated-assets folder (a generated.ImageFile
request, which the exporter writes: generated.fulfil; meshes.generated_dir(), copied into OUTDIR by
assets.collect), named by the source's name, the new mapping and resolution; the conversion is deterministic,
so the same input gives the same bytes.
"""
from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np

from ... import equal_area, images, meshes
from ...errors import ConversionError, Loc, MissingAsset
from ...generated import ImageFile


MAPPINGS = ("latlong", "equal_area")


_LABEL = {"latlong": "lat-long", "equal_area": "equal-area"}


# (source, its mtime and size, target mapping, resolution option, supersample) -> (path, detail) of the map
# requested; reused while that file exists (the exporter wrote the request)
_DONE: dict[tuple, tuple[Path, str]] = {}


def _option_int(options: dict, key: str, default: int | None) -> int | None:
    v = options.get(key)
    if v is None:
        return default
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
        raise ConversionError(f"option {key} must be a positive integer, not {v!r}")
    return int(v)


def _rgb(px: np.ndarray) -> tuple[np.ndarray, list[str]]:
    """The RGB an environment light uses (pbrt-v4's ImageInfiniteLight requires R, G, B)."""
    if px.shape[2] == 1:
        return np.repeat(px, 3, axis=2), ["grey copied to R, G, B"]
    if px.shape[2] == 4:
        return px[:, :, :3], ["alpha dropped"]
    return px, []


def _path(src: Path, target: str, size: str, key: tuple) -> Path:
    """Where the resampled map of `key` is generated: a folder of its own (named by the key's hash, which
    assets._relative leaves out of the name in OUTDIR), so the name a conversion writes depends on its own scene
    only, never on what an earlier conversion in the same process generated; two maps of one scene that share a
    name are told apart by the asset plan (a `-2` suffix)."""
    safe = "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in src.stem) or "envmap"
    folder = "@" + hashlib.sha1(repr(key).encode()).hexdigest()[:12]
    return meshes.generated_dir() / "envmaps" / folder / f"{safe}-{target}-{size}.exr"


def remap_envmap(e: dict, scene: dict, target: str) -> tuple[dict, str, bool]:
    """The envmap as a float EXR in the `target` mapping with its `gamma` applied (t^gamma, docs/canonical.md
    9): resampled when the mapping differs, linearised when the map has a gamma, both in one pass."""
    params = e.get("params") or {}
    mapping = params.get("mapping", "latlong")
    gamma = params.get("gamma")
    if mapping not in MAPPINGS:
        raise ConversionError(f"envmap mapping {mapping!r} is not one of {', '.join(MAPPINGS)}", Loc.of_element(e))
    if mapping == target and gamma is None:
        raise ConversionError(f"envmap is already {_LABEL[target]}, yet the target's rule does not take it", Loc.of_element(e))
    f = params.get("filename")
    if not isinstance(f, dict) or "file" not in f:
        raise ConversionError("envmap without an image file cannot be resampled", Loc.of_element(e))
    src = Path(f["file"])
    if not src.is_file():
        raise MissingAsset(f"referenced environment map not found: {src}", Loc.of_element(e))
    options = scene.get("options") or {}
    resolution = _option_int(options, "envmap_resolution", None)
    supersample = _option_int(options, "envmap_supersample", equal_area.DEFAULT_SUPERSAMPLE)
    st = src.stat()
    resample = mapping != target
    key = (str(src.resolve()), st.st_mtime_ns, st.st_size, target, resolution if resample else None,
           supersample if resample else None, gamma)
    done = _DONE.get(key)
    file: Path | ImageFile
    if done is not None and done[0].is_file():
        file, detail = done
    else:
        try:
            image = images.read_image(src)
        except images.ImageError as exc:
            # MissingAsset, so that --missing-assets=warn reports it instead of failing.
            raise MissingAsset(f"environment map {src} cannot be read: {exc.message}", Loc.of_element(e)) from None
        px, notes = _rgb(image.pixels)
        bad = int(np.count_nonzero(~np.isfinite(px)))
        if bad:
            px = np.where(np.isfinite(px), px, 0.0)
            notes.append(f"{bad} non-finite values set to 0")
        steps = []
        if gamma is not None:
            g = float(gamma)
            neg = int(np.count_nonzero(px < 0))
            px = np.maximum(px.astype(np.float64), 0.0) ** g
            steps.append(f"gamma {g:g} applied (texel^{g:g}{', stored values / ' + str(2 ** image.bit_depth - 1) if image.encoding == 'srgb' else ''})")
            if neg:
                notes.append(f"{neg} negative values set to 0 before the gamma")
        elif image.encoding == "srgb":
            notes.append(f"{image.bit_depth}-bit values resampled as stored (value/{2 ** image.bit_depth - 1}, not linearised)")
        h, w = px.shape[:2]
        try:
            if not resample:
                out_px, size = px.astype(np.float32), f"{w}x{h}"
            elif target == "equal_area":
                r = equal_area.resample_latlong_to_equal_area(px, resolution, supersample)
                out_px, size = r.image, f"{r.image.shape[0]}"
                steps.append(f"{w}x{h} lat-long -> {size}x{size} equal-area")
            else:
                r = equal_area.resample_equal_area_to_latlong(px, resolution, None, supersample)
                out_px, size = r.image, f"{r.image.shape[1]}x{r.image.shape[0]}"
                steps.append(f"{w}x{h} equal-area -> {size} lat-long")
        except ValueError as exc:
            raise ConversionError(f"environment map {src}: {exc}", Loc.of_element(e)) from None
        label = target if gamma is None else (f"{target}-g{float(gamma):g}" if resample else f"linear-g{float(gamma):g}")
        out = _path(src, label, size, key)
        file = ImageFile(np.asarray(out_px, dtype=np.float32), out)
        detail = ", ".join(steps)
        if resample:
            factors = ", ".join(f"{x:.6g}" for x in r.factor)
            detail += (f", {supersample}x{supersample} samples per texel, total radiance "
                       f"{r.change_percent:+.4f}% (renormalised by x{factors}; {r.raw_change_percent:+.4f}% before)")
        detail += f"; written as float EXR {out.name}"
        if notes:
            detail += "; " + "; ".join(notes)
        _DONE[key] = (out, detail)
    new_params = dict(params)
    new_params.pop("gamma", None)
    new_params["filename"] = {"file": str(file) if isinstance(file, Path) else file}
    new_params["mapping"] = target
    e = dict(e)
    e["params"] = new_params
    return e, detail, not resample  # raising texels to a power into a float image is exact; resampling is not
