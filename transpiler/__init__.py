"""transpiler: convert scene descriptions between physically based renderers."""
__version__ = "0.1.0"
