"""transpiler: convert scene descriptions between physically based renderers."""
from __future__ import annotations

from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

__all__ = ["Scene", "load", "save", "convert", "convert_many", "TranspileError", "__version__"]

#: The public names and the modules that define them, imported on first use (PEP 562): `transpiler --help`
#: and every submodule import need neither the engine nor its dependencies.
_LAZY = {"Scene": "api", "load": "api", "save": "api", "convert": "api", "convert_many": "batch",
         "TranspileError": "errors"}

if TYPE_CHECKING:
    from .api import Scene, convert, load, save
    from .batch import convert_many
    from .errors import TranspileError


def __getattr__(name: str) -> Any:
    """Import a public name's module when the name is first asked for."""
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    from importlib import import_module

    value = getattr(import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
