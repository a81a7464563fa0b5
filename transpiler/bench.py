"""Benchmarks from the source tree: `python -m transpiler.bench NAME [ARGS...]`.

    python -m transpiler.bench accuracy [--quick] [--out DIR]   error against time of the approximate steps
    python -m transpiler.bench meshes [ARGS...]                 mesh I/O speed (benchmarks/meshes.py)

The benchmarks live in the repository's benchmarks/ folder, not in the installed package: from an installed
wheel this says so and exits with status 2.
"""
from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"
NAMES = {"accuracy": "accuracy.py", "meshes": "meshes.py"}
NO_SOURCE = "transpiler.bench: the benchmarks are in the source tree (benchmarks/), which is not here"


def main(argv: list[str] | None = None) -> int:
    """Run benchmarks/NAME.py's main with the remaining arguments."""
    args = sys.argv[1:] if argv is None else list(argv)
    if not args or args[0] not in NAMES:
        print(f"usage: python -m transpiler.bench {{{','.join(NAMES)}}} [ARGS...]", file=sys.stderr)
        return 2
    path = BENCHMARKS / NAMES[args[0]]
    if not path.is_file():
        print(f"{NO_SOURCE} ({path} is missing): run it from a clone of the repository", file=sys.stderr)
        return 2
    spec = importlib.util.spec_from_file_location(f"_bench_{args[0]}", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return int(module.main(args[1:]) or 0)


if __name__ == "__main__":
    sys.exit(main())
