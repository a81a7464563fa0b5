"""LuxCoreRender 2.x SDL writer: the exported native tree -> a .cfg (render settings, naming the scene)
and a .scn (camera, textures, volumes, materials, lights, shapes, objects), rendered by
templates/luxcore.cfg.j2 and templates/luxcore.scn.j2.

What it arranges is LuxCore's structure, not semantics (the rule tables decided those): in LuxCore
emission and volumes belong to materials, so an object with an area emitter or media gets its own copy
of its material carrying them (LuxCoreRender/LuxCore src/slg/scene/parsematerials.cpp); each object gets
a shape definition (`mesh` + `ply`) and an object (`shape`, `material`, `transformation` column-major); names
are made LuxCore-safe (no `.`, no spaces; src/luxrays/utils/properties.cpp). Numbers are formatted by numpy (writers/common.py): never NaN or inf."""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..errors import ConversionError
from ..native import NativeScene, Node, Param
from .common import comment_text, controls_replaced, environment, num, nums, value_kind

_SAFE = re.compile(r"[^A-Za-z0-9_\-]")
# The engine picks what renders on a CPU (PATHOCL would need an OpenCL device: "No hardware device selected or available").
_ENGINES = {"integrator"}


def _quote(s: str) -> str:
    """A quoted LuxCore value: backslash and quote escaped (as transpiler/readers/luxcore.py reads them); a control
    character, which a one-line property cannot hold, as `_`."""
    return '"' + controls_replaced(str(s)).replace("\\", "\\\\").replace('"', '\\"') + '"'


class _Names:
    """LuxCore-safe, unique names per category."""

    def __init__(self) -> None:
        self.map: dict[tuple[str, str], str] = {}
        self.used: dict[str, set[str]] = {}
        # (cat, base) -> the suffix the last search for a free `base_k` ended at: names are never freed, so the
        # next free one is not below it (a search from 2 for each of 100,000 unnamed lights was quadratic).
        self.next: dict[tuple[str, str], int] = {}

    def __call__(self, cat: str, name: str | None) -> str:
        key = (cat, name or "")
        if key in self.map and name is not None:
            return self.map[key]
        base = _SAFE.sub("_", name or cat.rstrip("s")) or cat.rstrip("s")
        used = self.used.setdefault(cat, set())
        out, k = base, self.next.get((cat, base), 1)
        if k > 1:
            out = f"{base}_{k}"
        while out in used:
            k += 1
            out = f"{base}_{k}"
        self.next[(cat, base)] = k
        used.add(out)
        if name is not None:
            self.map[key] = out
        return out


class _Writer:
    def __init__(self, native: NativeScene):
        self.native = native
        self.names = _Names()

    def value(self, key: str, p: Param) -> str | None:
        v, slot = p.value, p.type
        if isinstance(v, dict) and "native" in v:
            v = v["value"]
        if v is None:
            return None
        if isinstance(v, dict):
            kind = value_kind(v)
            if kind == "rgb":
                return nums(np.asarray(v["rgb"], dtype=np.float64))
            if kind == "texture":
                return _quote(self.names("textures", v["texture"]))
            if kind == "ref":
                return _quote(self.names("materials", v["ref"]))
            if kind == "medium":
                return _quote(self.names("volumes", v["medium"]))
            if kind == "file":
                return _quote(v["file"])
            raise ConversionError(f"property {key!r}: cannot write a {kind} value in LuxCore SDL")
        if slot == "material" and isinstance(v, str):
            return _quote(self.names("materials", v))
        if slot == "texture" and isinstance(v, str):
            return _quote(self.names("textures", v))
        if isinstance(v, (bool, np.bool_)):
            return "1" if v else "0"
        if isinstance(v, str):
            return _quote(v)
        if isinstance(v, (int, float, np.integer, np.floating)):
            if slot == "spectrum":  # a colour property takes three numbers (light colours refuse one)
                return nums(np.full(3, float(v)))
            return num(v)
        if isinstance(v, (list, tuple, np.ndarray)):
            a = np.asarray(v)
            if a.dtype.kind in "OUS":
                return " ".join(_quote(x) for x in a.reshape(-1))
            return nums(a)
        raise ConversionError(f"property {key!r}: no LuxCore syntax for {type(v).__name__}")

    def props(self, prefix: str, node: Node, skip: tuple[str, ...] = ()) -> list[tuple[str, str]]:
        out = []
        for k, p in node.params.items():
            if k in skip or k.startswith("@"):
                continue
            text = self.value(k, p)
            if text is not None:
                out.append((f"{prefix}{k}", text))
        return out

    @staticmethod
    def matrix(m: np.ndarray) -> str:
        return nums(np.asarray(m, dtype=np.float64).reshape(4, 4).T.reshape(16))  # column-major (properties.cpp Property::Get<Matrix4x4>)

    def scene(self) -> list[tuple[str, list[tuple[str, str]]]]:
        by_kind: dict[str, list[Node]] = {}
        for n in self.native.nodes:
            by_kind.setdefault(n.kind, []).append(n)
        # LuxCore refuses a scene without a camera (src/slg/renderconfig.cpp): with none in the source, the default view
        # of Mitsuba and LuxCore alike (at the origin, looking along +z; src/slg/scene/parsecamera.cpp).
        camera: list[tuple[str, str]] = [("scene.camera.type", "perspective"), ("scene.camera.lookat.orig", "0 0 0"),
                                         ("scene.camera.lookat.target", "0 0 1"), ("scene.camera.up", "0 1 0")]
        for n in by_kind.get("camera", [])[:1]:
            camera = [("scene.camera.type", n.type)] + self.props("scene.camera.", n)
        textures: list[tuple[str, str]] = []
        for n in by_kind.get("texture", []):
            name = self.names("textures", n.id)
            textures.append((f"scene.textures.{name}.type", n.type))
            textures += self.props(f"scene.textures.{name}.", n)
        volumes: list[tuple[str, str]] = []
        for n in by_kind.get("medium", []):
            name = self.names("volumes", n.id)
            volumes.append((f"scene.volumes.{name}.type", n.type))
            volumes += self.props(f"scene.volumes.{name}.", n)
        materials: list[tuple[str, str]] = []
        mat_nodes: dict[str, Node] = {}
        for n in by_kind.get("material", []):
            name = self.names("materials", n.id)
            mat_nodes[name] = n
            materials.append((f"scene.materials.{name}.type", n.type))
            materials += self.props(f"scene.materials.{name}.", n)
        lights: list[tuple[str, str]] = []
        for n in by_kind.get("light", []):
            name = self.names("lights", n.id)  # None: a fresh light, light_2, ...
            lights.append((f"scene.lights.{name}.type", n.type))
            lights += self.props(f"scene.lights.{name}.", n)
            if n.transform is not None:
                lights.append((f"scene.lights.{name}.transformation", self.matrix(n.transform)))
        shapes: list[tuple[str, str]] = []
        objects: list[tuple[str, str]] = []
        variants: dict[tuple, str] = {}
        default_material = None
        for n in by_kind.get("shape", []):
            name = self.names("objects", n.id)
            sname = self.names("shapes", name)
            shapes.append((f"scene.shapes.{sname}.type", n.type))
            shapes += self.props(f"scene.shapes.{sname}.", n)
            mat = n.children.get("bsdf")
            mname = self.names("materials", mat) if isinstance(mat, str) else None
            if mname is None:
                if default_material is None:
                    default_material = self.names("materials", "_default_matte")
                    materials += [(f"scene.materials.{default_material}.type", "matte"),
                                  (f"scene.materials.{default_material}.kd", "0.5 0.5 0.5")]
                mname = default_material
            emitter = n.children.get("emitter")
            media = tuple((r, n.children[r]) for r in ("interior", "exterior") if isinstance(n.children.get(r), str))
            if emitter is not None or media:
                emit = tuple((k, v) for k, v in self.props("", emitter)) if isinstance(emitter, Node) else ()
                key = (mname, emit, media)
                if key not in variants:
                    vname = self.names("materials", f"{mname}__{name}")
                    variants[key] = vname
                    base = mat_nodes.get(mname)
                    materials.append((f"scene.materials.{vname}.type", base.type if base else "matte"))
                    if base is not None:
                        materials += self.props(f"scene.materials.{vname}.", base)
                    elif mname == default_material:
                        materials.append((f"scene.materials.{vname}.kd", "0.5 0.5 0.5"))
                    materials += [(f"scene.materials.{vname}.{k}", v) for k, v in emit]
                    materials += [(f"scene.materials.{vname}.volume.{r}", _quote(self.names("volumes", m)))
                                  for r, m in media]
                mname = variants[key]
            objects += [(f"scene.objects.{name}.shape", _quote(sname)),
                        (f"scene.objects.{name}.material", _quote(mname))]
            if n.transform is not None and not np.allclose(n.transform, np.eye(4)):
                objects.append((f"scene.objects.{name}.transformation", self.matrix(n.transform)))
        return [("camera", camera), ("textures", textures), ("volumes", volumes), ("materials", materials),
                ("lights", lights), ("shapes", shapes), ("objects", objects)]

    def config(self) -> list[tuple[str, str]]:
        out: list[tuple[str, str]] = []
        nodes = {n.kind: n for n in reversed(self.native.nodes)
                 if n.kind in ("film", "filter", "sampler", "integrator")}
        film = nodes.get("film")
        if film is not None:
            out += self.props("", film)
        filt = nodes.get("filter")
        if filt is not None:
            out.append(("film.filter.type", filt.type))
            out += self.props("", filt)
        sampler = nodes.get("sampler")
        out.append(("sampler.type", sampler.type if sampler is not None else "SOBOL"))
        if sampler is not None:
            out += self.props("", sampler)
        if not any(k == "batch.haltspp" for k, _ in out):
            out.append(("batch.haltspp", "16"))  # a batch render must end (src/slg/film/filmparse.cpp)
        integ = nodes.get("integrator")
        out.append(("renderengine.type", integ.type if integ is not None else "PATHCPU"))
        if integ is not None:
            out += self.props("", integ)
        return out


def write(native: NativeScene, source: str, stem: str | None = None) -> list[tuple[str, str]]:
    """The scene as [(".cfg", cfg text), (".scn", scene text)]; the cfg names `<stem>.scn` next to it
    (api.save() prefixes the same stem, so a renamed output still finds its scene file)."""
    w = _Writer(native)
    sections = w.scene()
    stem = stem or Path(source).stem
    env = environment(False)
    scn = env.get_template("luxcore.scn.j2").render(source=comment_text(source), sections=sections)
    cfg = env.get_template("luxcore.cfg.j2").render(source=comment_text(source), scene_file=_quote(stem + ".scn"),
                                                    props=w.config(), output=_quote(stem + ".exr"),
                                                    output_raw=_quote(stem + "-raw.exr"))
    return [(".cfg", cfg), (".scn", scn)]
