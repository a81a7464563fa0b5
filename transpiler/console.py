"""The `transpiler` command's entry point: process settings that must precede the first numpy import, then
the CLI (transpiler/cli.py)."""
from __future__ import annotations

import os


def main() -> int:
    """Run the CLI with OpenBLAS on one thread unless the caller chose otherwise: the conversions do no
    linear algebra beyond 4x4 matrices and per-vertex products, and the thread pool OpenBLAS starts when numpy
    is imported costs about 80 ms of CPU per call on a 2-core machine, a third of a small conversion."""
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    from .cli import main as cli_main

    return cli_main()
