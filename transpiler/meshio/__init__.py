"""Mesh files read and written with numpy: PLY, Wavefront OBJ, Mitsuba .serialized.

Every reader returns `Mesh` objects whose arrays are numpy end to end; no
Python loop runs per vertex or per face.
"""
from .mesh import Mesh

__all__ = ["Mesh"]
