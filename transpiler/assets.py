"""Referenced files (meshes, images, spectra): copied next to the output scene
with relative paths, so that OUTDIR renders where it lies."""
from __future__ import annotations

import os
from pathlib import Path

from .errors import ConversionError, MissingAsset
from .native import NativeScene, Node
from .report import Report


def collect(native: NativeScene, source_dir: Path, missing: str, report: Report,
            readable_images: set[str] | None = None) -> dict[Path, str]:
    """Rewrite every {"file": abs} value to a path relative to OUTDIR; return source -> relative name.

    An image (slot `image`) in a format the target does not read is converted first."""
    plan: dict[Path, str] = {}
    used: set[str] = set()
    roots: list[tuple[Path, Path]] = []
    relative: dict[Path, str] = {}  # thousands of shapes name a few files: each is placed once
    folders: dict[Path, Path] = {}  # each folder resolved once: thousands of generated meshes share one

    def _rel(src: Path) -> str:
        rel = relative.get(src)
        if rel is None:
            if not roots:
                from .meshes import generated_dir

                roots.append((generated_dir().resolve(), source_dir.resolve()))
            rel = relative[src] = _relative(src, source_dir, roots[0], _resolved(src, folders))
        return rel

    def visit(node: Node) -> None:
        for name, p in list(node.params.items()):
            v = p.value
            key = "file" if isinstance(v, dict) and "file" in v else "spectrum_file"
            if isinstance(v, dict) and key in v:
                src = Path(v[key])
                if not src.is_file():
                    where = f"{node.kind} {node.id or node.type} parameter {name!r}"
                    if missing == "warn":
                        report.add("export", where, "dropped", reason=f"referenced file {src} is missing; path kept")
                        p.value = _rel(src) if key == "file" else {key: _rel(src)}
                        continue
                    raise MissingAsset(f"{where}: referenced file not found: {src}", node.loc)
                wanted = _printable_name(_rel(src))
                if p.type == "image" and readable_images is not None:
                    src, wanted = _readable_image(src, wanted, readable_images, node, name, report)
                rel = plan.get(src)
                if rel is None:
                    rel = wanted
                    base, k = rel, 1
                    while rel in used:
                        k += 1
                        stem, dot, ext = base.rpartition(".")
                        rel = f"{stem}-{k}.{ext}" if dot else f"{base}-{k}"
                    used.add(rel)
                    plan[src] = rel
                p.value = rel if key == "file" else {key: rel}
        for child in node.children.values():
            if isinstance(child, Node):
                visit(child)

    try:
        for node in native.nodes:
            visit(node)
    finally:
        del visit, _rel  # each is a closure cell of the other's scope: a cycle holding the report and the scene
    return plan


def missing_files(tree: dict) -> list[Path]:
    """Every referenced file of a canonical tree that does not exist, once each, in the tree's order."""
    seen: dict[str, None] = {}

    def walk(v) -> None:
        if isinstance(v, dict):
            for k, x in v.items():
                if k in ("file", "spectrum_file") and isinstance(x, str):
                    if x not in seen and not Path(x).is_file():
                        seen[x] = None
                else:
                    walk(x)
        elif isinstance(v, list):
            for x in v:
                walk(x)

    walk({k: v for k, v in tree.items() if k != "source"})
    return [Path(f) for f in seen]


def missing_summary(exc: MissingAsset, tree: dict, source_dir: Path, shown: int = 3) -> MissingAsset:
    """The first missing file's error, told how many are missing in all (Bitterli's bathroom references
    865 absent files) with the first few, and how to convert without them."""
    missing = missing_files(tree)
    missing.sort(key=lambda p: str(p) not in exc.message)  # the one the error names first
    if len(missing) <= 1:
        exc.message += " (--missing-assets warn converts without it)"
        return exc
    names = [_shown(p, source_dir) for p in missing[:shown]]
    exc.message += (f"; {len(missing)} referenced files are missing ({', '.join(names)}"
                    f"{', ...' if len(missing) > shown else ''}): --missing-assets warn converts without them")
    return exc


def _shown(path: Path, source_dir: Path) -> str:
    try:
        return path.relative_to(source_dir).as_posix()
    except ValueError:
        return str(path)


def _printable_name(rel: str) -> str:
    """An asset's name in OUTDIR as every target's strings can hold it: a control character (a newline in a file
    name; no LuxCore property or XML attribute keeps one) or a `$` (Mitsuba substitutes `$name`, and 0.6 has no
    escape for it) is `_`."""
    if "$" not in rel and rel.isprintable():
        return rel
    return "".join("_" if c == "$" or (c < " " or c == "\x7f") else c for c in rel)


def _resolved(src: Path, folders: dict[Path, Path]) -> Path:
    """`src.resolve()`, with its folder's resolution kept in `folders` for the next file of the same folder
    (resolving walks every component with an lstat); a file that is itself a symlink is resolved whole."""
    if src.name in ("", ".", "..") or os.path.islink(src):
        return src.resolve()
    parent = src.parent
    folder = folders.get(parent)
    if folder is None:
        folder = folders[parent] = parent.resolve()
    return folder / src.name


def _relative(src: Path, source_dir: Path, roots: tuple[Path, Path] | None = None,
              resolved: Path | None = None) -> str:
    """Keep the folder layout below the scene's folder (or below the generated files' folder); flatten anything
    outside it. `roots`: the generated folder and `source_dir`, resolved (by the caller, once for many files);
    `resolved`: `src` resolved, when the caller has it."""
    if roots is None:
        from .meshes import generated_dir

        roots = (generated_dir().resolve(), source_dir.resolve())
    if resolved is None:
        resolved = src.resolve()
    try:
        rel = resolved.relative_to(roots[0])
    except ValueError:
        pass
    else:  # a generator's own folder for one key (`@<hash>`, converters/common/envmap_mapping.py) is not part of the name
        return Path(*(part for part in rel.parts if not part.startswith("@"))).as_posix()
    try:
        return resolved.relative_to(roots[1]).as_posix()
    except ValueError:
        return Path("assets", src.name).as_posix()


def copy_into(plan: dict[Path, str], stage: Path, moves: frozenset[Path] | set[Path] = frozenset()) -> None:
    """Put each planned file at its name in the staging folder: a copy, or, for the generated files in `moves`
    (an export's own, which nothing else names: generated.recording), a rename when the two folders are on
    one file system (no second write of every generated mesh)."""
    import shutil

    made: set[Path] = set()
    for src, rel in sorted(plan.items(), key=lambda kv: kv[1]):
        dest = stage / rel
        if dest.parent not in made:
            dest.parent.mkdir(parents=True, exist_ok=True)
            made.add(dest.parent)
        if src in moves:
            try:
                os.rename(src, dest)
            except OSError:  # another file system (EXDEV), or a name the rename refuses: copy it
                shutil.copyfile(src, dest)
        else:
            shutil.copyfile(src, dest)
        os.chmod(dest, 0o644)


_IMAGE_EXT = {".png": "png", ".jpg": "jpeg", ".jpeg": "jpeg", ".exr": "exr", ".hdr": "hdr", ".rgbe": "hdr",
              ".pfm": "pfm", ".tga": "tga", ".bmp": "bmp"}
_EXT_OF = {"png": ".png", "jpeg": ".jpg", "exr": ".exr", "hdr": ".hdr", "pfm": ".pfm", "tga": ".tga", "bmp": ".bmp"}


def _readable_image(src: Path, rel: str, readable: set[str], node: Node, name: str,
                    report: Report) -> tuple[Path, str]:
    """The image itself if the target reads its format, else a converted copy (in the generated
    folder) and its name in OUTDIR: the same place, with the new format's extension."""
    fmt = _IMAGE_EXT.get(src.suffix.lower())
    if fmt is None or fmt in readable:
        return src, rel
    from . import images
    from .meshes import generated_dir

    target = images.pick_target_format(fmt, readable)
    new_rel = str(Path(rel).with_suffix(_EXT_OF[target]).as_posix())
    dest = generated_dir() / "converted" / new_rel
    dest.parent.mkdir(parents=True, exist_ok=True)
    try:
        reason = images.convert_image(src, dest)
    except (ValueError, OSError) as exc:
        raise ConversionError(f"{node.kind} {node.id or node.type} parameter {name!r}: cannot convert image {src}: {exc}")
    report.add("export", f"{node.kind} {node.id or node.type}", "converted" if fmt in ("jpeg", "bmp", "tga") else
               "approximated", param=name, converter=f"image.{fmt}_to_{target}",
               reason=f"the target does not read {fmt} images: {reason}")
    return dest, new_rel
