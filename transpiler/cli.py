"""Command line: `transpiler convert | lint | formats` (contracts in DESIGN.md).

Exit status: 0 done, 1 the input or the conversion failed (one located line
on stderr, never a traceback), 2 wrong usage.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from . import __version__, formats


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="transpiler", description="Convert scenes between physically based renderers.")
    p.add_argument("--version", action="version", version=f"transpiler {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    c = sub.add_parser("convert", help="convert a scene to another format")
    c.add_argument("input", type=Path)
    c.add_argument("--to", required=True, choices=formats.writable(), metavar="FORMAT")
    c.add_argument("--from", dest="from_format", choices=sorted(formats.FORMATS), metavar="FORMAT")
    c.add_argument("-o", "--output", required=True, type=Path, metavar="OUTDIR")
    c.add_argument("--report", type=Path, metavar="FILE", help="write the full conversion report as JSON")
    c.add_argument("--strict", action="store_true", help="fail on any approximation or drop")
    c.add_argument("--missing-assets", choices=("error", "warn"), default="error",
                   help="a referenced file that does not exist: fail (default) or report it")
    c.add_argument("--allow-outside-assets", action="store_true",
                   help="accept referenced files outside the input scene's folder")
    c.add_argument("--tessellation", type=int, metavar="N",
                   help="segments around a full circle when a shape the target lacks is tessellated (default 64)")
    c.add_argument("--envmap-resolution", type=int, metavar="N",
                   help="size of a resampled environment map: the side of an equal-area square, the width of a "
                        "lat-long map (default: the source's texel count)")
    c.add_argument("--envmap-supersample", type=int, metavar="S",
                   help="S x S samples per texel when an environment map is resampled (default 4)")
    c.add_argument("-q", "--quiet", action="store_true", help="no summary on stderr")
    lint = sub.add_parser("lint", help="validate rule tables")
    lint.add_argument("rules_dir", nargs="?", type=Path)
    sub.add_parser("formats", help="list the supported formats")
    return p


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.command == "formats":
            for f in formats.FORMATS.values():
                print(f"{f.id}\t{f.description}")
            return 0
        if args.command == "lint":
            from .lint import lint
            from .resources import rules_dir

            directory = args.rules_dir or rules_dir()
            if not directory.is_dir():
                print(f"transpiler: error: {directory}: not a directory", file=sys.stderr)
                return 2
            problems = lint(directory)
            for line in problems:
                print(line, file=sys.stderr)
            if not problems:
                print(f"{directory}: all rule tables valid")
            return 1 if problems else 0
        return _convert(args)
    except KeyboardInterrupt:
        print("transpiler: interrupted", file=sys.stderr)
        return 1


def _convert(args: argparse.Namespace) -> int:
    from .api import convert
    from .errors import TranspileError

    try:
        path, report = convert(args.input, args.output, args.to, from_format=args.from_format, strict=args.strict,
                               missing_assets=args.missing_assets, allow_outside_assets=args.allow_outside_assets,
                               tessellation=args.tessellation, envmap_resolution=args.envmap_resolution,
                               envmap_supersample=args.envmap_supersample)
    except TranspileError as exc:
        if exc.loc is None:
            exc.loc = _default_loc(args.input)
        print(f"transpiler: error: {exc}", file=sys.stderr)
        return 1
    except OSError as exc:
        print(f"transpiler: error: {exc.filename or args.input}: {exc.strerror or exc}", file=sys.stderr)
        return 1
    except Exception as exc:  # a bug: still one line, never a traceback
        print(f"transpiler: internal error converting {args.input}: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1
    if args.report:
        args.report.parent.mkdir(parents=True, exist_ok=True)
        args.report.write_text(report.to_json() + "\n", encoding="utf-8")
    if not args.quiet:
        print(report.summary(), file=sys.stderr)
        print(f"wrote {path}", file=sys.stderr)
    return 0


def _default_loc(path: Path):
    from .errors import Loc

    return Loc(str(path))


if __name__ == "__main__":
    sys.exit(main())
