"""Generated files as requests: what a converter asks to be written, and the one place that writes it.

A converter is a function of values (docs/architecture.md, "converters"): it never writes a file. When its result
needs a new file (a mesh as PLY or OBJ for a target that reads no inline mesh, a PLY with LuxCore's s/t uv names,
an environment map resampled into another mapping), it puts a request where the file's value goes,
`{"file": MeshFile(...)}` or `{"file": ImageFile(...)}`; the exporter hands every converter's and fallback's
result to `fulfil`, which writes the requested files into the generated folder (meshes.generated_dir; put into
OUTDIR by assets.copy_into, moved there when this export wrote them: `recording`) and puts their paths in place,
before any rule or converter reads the value. The file's name is decided by the request alone (a mesh by its
content: meshes.generated_path), so a request gives the same bytes and the same name wherever it is written.

Requests are immutable and copied by reference (the exporter's step cache deep-copies results: engine/steps.py).
"""
from __future__ import annotations

import threading
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterator

import numpy as np

if TYPE_CHECKING:
    from .meshio.mesh import Mesh


class FileRequest:
    """A file a converter asks for: `path()` says where it will be, `write()` writes it there (once)."""

    def path(self) -> Path:
        raise NotImplementedError

    def write(self) -> Path:
        raise NotImplementedError

    def __deepcopy__(self, memo: dict) -> "FileRequest":
        return self  # immutable: a copied result shares its request (and its arrays)


@dataclass(frozen=True, eq=False)
class MeshFile(FileRequest):
    """A mesh to write as a generated `suffix` file ("ply" or "obj") named after `stem` and its content
    (meshes.write_generated). `renamed`: a variant of that PLY whose header has these (old, new) byte strings
    replaced (same length), written beside it with `variant` added to its name (LuxCore's `s t` uv names)."""

    mesh: "Mesh"
    stem: str
    suffix: str = "ply"
    variant: str = ""
    renamed: tuple[tuple[bytes, bytes], ...] = ()

    def path(self) -> Path:
        from .meshes import generated_path

        base = generated_path(self.mesh, self.stem, self.suffix)
        return base.with_name(base.stem + self.variant + base.suffix) if self.variant else base

    def write(self) -> Path:
        from .meshes import ensure_generated

        base, fresh = ensure_generated(self.mesh, self.stem, self.suffix)
        if fresh:
            _made(base)
        if not self.variant:
            return base
        path = base.with_name(base.stem + self.variant + base.suffix)
        if not path.exists():
            _made(path)
            data = bytearray(base.read_bytes())
            end = data.find(b"end_header")
            head = bytes(data[:end])
            for old, new in self.renamed:
                head = head.replace(old, new)
            data[:end] = head  # the renames keep the header's length
            path.write_bytes(bytes(data))
        return path


@dataclass(frozen=True, eq=False)
class ImageFile(FileRequest):
    """Linear float pixels (H, W, C) to write as the float image `target` (a path in the generated folder, its
    extension naming the format: images.write_image)."""

    pixels: np.ndarray
    target: Path

    def path(self) -> Path:
        return self.target

    def write(self) -> Path:
        from . import images

        if self.target.exists():  # the target's name is decided by what it holds (envmap_mapping._path)
            return self.target
        self.target.parent.mkdir(parents=True, exist_ok=True)
        _made(self.target)
        images.write_image(images.Image(np.asarray(self.pixels, dtype=np.float32), "linear", 32, "exr"), self.target)
        return self.target


_MADE = threading.local()


@contextmanager
def recording() -> Iterator[set[Path]]:
    """Collect the files that requests write inside the block (not those already there): an export's own
    files, which nothing else names, so OUTDIR may take them by a move rather than a copy (assets.copy_into).
    A later request for the same file writes it again, since it is gone from the generated folder."""
    outer = getattr(_MADE, "files", None)
    _MADE.files = made = set()
    try:
        yield made
    finally:
        _MADE.files = outer


def _made(path: Path) -> None:
    files = getattr(_MADE, "files", None)
    if files is not None:
        files.add(path)


def fulfil(value: Any) -> Any:
    """A parameter value with its request written: `{"file": FileRequest}` becomes `{"file": "<path>"}` (a new
    dict); any other value is returned as it is."""
    if isinstance(value, dict) and isinstance(value.get("file"), FileRequest):
        out = dict(value)
        out["file"] = str(value["file"].write())
        return out
    return value


def fulfil_element(e: Any) -> Any:
    """A canonical element a fallback returned, with the requests among its parameters written (in place)."""
    params = e.get("params") if isinstance(e, dict) else None
    if isinstance(params, dict):
        for k, v in params.items():
            if isinstance(v, dict) and isinstance(v.get("file"), FileRequest):
                params[k] = fulfil(v)
    return e
