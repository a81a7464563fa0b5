"""transpiler: convert scene descriptions between physically based renderers."""
__version__ = "0.1.0"

from .api import Scene, convert, load, save  # noqa: E402
from .batch import convert_many  # noqa: E402
from .errors import TranspileError  # noqa: E402

__all__ = ["Scene", "load", "save", "convert", "convert_many", "TranspileError", "__version__"]
