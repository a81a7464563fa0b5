"""Command line: `transpiler convert | verify | support | lint | formats | converters` (contracts in README.md, "Command line").

Exit status: 0 done, 1 the input or the conversion failed (one located line
on stderr, never a traceback), 2 wrong usage. `verify` adds 1 fail, 3 inconclusive,
4 not verifiable (no renderer here reads a side).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any, Callable

from . import __version__, formats
from .inputs import DEFAULT_MAX_INPUT_SIZE


def _parser(command: str | None = None) -> argparse.ArgumentParser:
    """The command line's parser; with `command` (a name of _COMMANDS), one that knows that command alone, which
    parses its arguments and words its errors alike, without building (and importing for) the others."""
    p = argparse.ArgumentParser(prog="transpiler", description="Convert scenes between physically based renderers.")
    p.add_argument("--version", action="version", version=f"transpiler {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    for name, add in _COMMANDS.items():
        if command is None or name == command:
            add(sub)
        else:  # a bare entry, so that the usage lines list every command as the whole parser's do
            sub.add_parser(name)
    return p


def _convert_arguments(sub: Any) -> None:
    c = sub.add_parser("convert", help="convert a scene to another format")
    c.add_argument("input", type=Path,
                   help="the scene file to convert (its main file: .pbrt, .xml, .lxs, .cfg), or a folder: every "
                        "scene below it is converted, into one folder of OUTDIR each")
    c.add_argument("--to", required=True, choices=formats.writable(), metavar="FORMAT",
                   help="the format to write: " + ", ".join(formats.writable()))
    c.add_argument("--from", dest="from_format", choices=formats.readable(), metavar="FORMAT",
                   help="the input's format (default: detected from the file's name and first bytes; "
                        "pbrt-v3 and pbrt-v4 by the directives they use)")
    c.add_argument("-o", "--output", required=True, type=Path, metavar="OUTDIR",
                   help="the folder to write the scene and every file it references into")
    c.add_argument("--report", type=Path, metavar="FILE", help="write the full conversion report as JSON")
    c.add_argument("--overwrite", action="store_true",
                   help="replace files that already exist in OUTDIR (without it the conversion refuses, "
                        "writing nothing)")
    c.add_argument("--strict", action="store_true", help="fail on any approximation or drop")
    c.add_argument("--missing-assets", choices=("error", "warn"), default="error",
                   help="a referenced file that does not exist: fail (default) or report it")
    c.add_argument("--allow-outside-assets", action="store_true",
                   help="accept referenced and included files outside the input scene's folder")
    c.add_argument("--max-input-size", type=_size, default=DEFAULT_MAX_INPUT_SIZE, metavar="SIZE",
                   help="refuse a scene file, or a compressed stream once inflated, larger than SIZE "
                        "(bytes, or with K, M, G; default 8G)")
    c.add_argument("--tessellation", type=int, metavar="N",
                   help="segments around a full circle when a shape the target lacks is tessellated (default 64)")
    c.add_argument("--envmap-resolution", type=int, metavar="N",
                   help="size of a resampled environment map: the side of an equal-area square, the width of a "
                        "lat-long map (default: the source's texel count)")
    c.add_argument("--envmap-supersample", type=int, metavar="S",
                   help="S x S samples per texel when an environment map is resampled (default 4)")
    c.add_argument("--jobs", type=int, default=1, metavar="N",
                   help="scenes converted at once, in N processes (folder input; default 1)")
    _accuracy_args(c)
    loud = c.add_mutually_exclusive_group()
    loud.add_argument("-q", "--quiet", action="store_true",
                      help="no summary on stderr, and no progress bar (shown on a terminal after a second)")
    loud.add_argument("-v", "--verbose", action="store_true",
                      help="after the summary, every report entry on stderr, one line each (what --report holds)")
    c.add_argument("--rules", type=Path, metavar="DIR", help="use the rule tables in DIR instead of the bundled ones")


def _verify_arguments(sub: Any) -> None:
    from .verify.settings import DEFAULT_SEEDS, DEFAULT_SPP, SPP_FACTOR

    v = sub.add_parser("verify", help="convert, render both sides with their own renderers, and compare")
    v.add_argument("input", type=Path, help="a scene file, or a folder of scenes")
    v.add_argument("--to", required=True, choices=formats.writable(), metavar="FORMAT")
    v.add_argument("--from", dest="from_format", choices=formats.readable(), metavar="FORMAT")
    v.add_argument("--reference", type=Path, metavar="FILE",
                   help="render this version of the scene (any format) instead of the source")
    v.add_argument("--size", default=None, metavar="W[xH]", help="render size (default 64 wide, the film's aspect)")
    v.add_argument("--spp", type=int, metavar="N",
                   help=f"samples per pixel of each render (default {DEFAULT_SPP}, "
                        + ", ".join(f"x{f} with {'smooth glass' if k == 'dielectric' else k}"
                                    for k, f in SPP_FACTOR.items()) + ")")
    v.add_argument("--seeds", type=int, metavar="K",
                   help=f"renders per side, with seeds 0..K-1 (default {DEFAULT_SEEDS}, at least 2)")
    v.add_argument("--tolerance", type=float, default=0.05, metavar="T",
                   help="largest relative difference of a tile mean that still passes (default 0.05)")
    v.add_argument("--pbrt", metavar="EXE", help="the pbrt-v4 executable (default: pbrt on PATH)")
    v.add_argument("--pbrt3", metavar="EXE", help="the pbrt-v3 executable (default: pbrt3 on PATH)")
    v.add_argument("--jobs", type=int, default=1, metavar="N", help="scenes verified at once (folder input)")
    v.add_argument("--rules", type=Path, metavar="DIR", help="use the rule tables in DIR instead of the bundled ones")
    v.add_argument("--allow-outside-assets", action="store_true",
                   help="accept referenced and included files outside the input scene's folder")
    _accuracy_args(v)
    v.add_argument("-o", "--output", required=True, type=Path, metavar="OUTDIR")
    v.add_argument("-q", "--quiet", action="store_true", help="no progress bar")


def _lint_arguments(sub: Any) -> None:
    lint = sub.add_parser("lint", help="validate rule tables: the schema, converter names, canonical names, "
                                       "expression names, format lines, parameter order, rules that never match "
                                       "(docs/rules.md)")
    lint.add_argument("rules_dir", nargs="?", type=Path)


def _formats_arguments(sub: Any) -> None:
    sub.add_parser("formats", help="list the supported formats")


def _support_arguments(sub: Any) -> None:
    from .support import add_arguments as support_arguments

    sp = sub.add_parser("support", help="what maps exactly, is converted, approximated or dropped between formats, "
                                        "from the rule tables (docs/support.md)")
    support_arguments(sp)


def _converters_arguments(sub: Any) -> None:
    cv = sub.add_parser("converters", help="list the value converters rules can name, with their source file:line and domains")
    cv.add_argument("names", nargs="*", metavar="NAME", help="converter names or prefixes (e.g. common.camera. or common.ior.named)")


#: Each command and what adds its parser, in the order `--help` lists them.
_COMMANDS: dict[str, Callable[[Any], None]] = {
    "convert": _convert_arguments, "verify": _verify_arguments, "lint": _lint_arguments,
    "formats": _formats_arguments, "support": _support_arguments, "converters": _converters_arguments}


def _size(text: str) -> int:
    """--max-input-size: a byte count with an optional K, M, G or T suffix (wrong usage otherwise)."""
    from .inputs import parse_size

    try:
        return parse_size(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _converters(names: list[str]) -> int:
    """Print each converter matching `names` (all when none): name, inverse, summary and domain."""
    from . import converters

    converters.load_all()
    chosen = [c for n, c in sorted(converters.REGISTRY.items())
              if not names or any(n == q or (q.endswith(".") and n.startswith(q)) for q in names)]
    if not chosen:
        print(f"transpiler: error: no converter named {' or '.join(names)} (`transpiler converters` lists them)",
              file=sys.stderr)
        return 2
    for c in chosen:
        print(f"{c.name}{'  (inverse ' + c.inverse + ')' if c.inverse else ''}\n    {_source_of(c.func)}\n"
              f"    {c.doc}\n    Domain: {c.domain}")
    return 0


def _source_of(func: Callable[..., Any]) -> str:
    """`file:line` of a converter's registration (its `@converter` line), the file relative to the folder that
    holds the package (`transpiler/converters/common/ior.py:12`), so that a rule's converter name leads to its code."""
    import inspect

    code = inspect.unwrap(func).__code__
    path = Path(code.co_filename).resolve()
    root = Path(__file__).resolve().parent.parent
    shown = path.relative_to(root) if path.is_relative_to(root) else path
    return f"{shown.as_posix()}:{code.co_firstlineno}"


def _accuracy_settings(args: argparse.Namespace) -> dict | None:
    """The --set knobs, checked against --accuracy before any work; None (after a one-line error) when bad."""
    from .accuracy import parse_sets, resolve

    try:
        settings = parse_sets(args.sets)
        resolve(args.accuracy, settings)
    except ValueError as exc:
        print(f"transpiler: error: {exc}", file=sys.stderr)
        return None
    return settings


def _accuracy_args(p: argparse.ArgumentParser) -> None:
    from .accuracy import KNOBS, LEVELS

    p.add_argument("--accuracy", choices=LEVELS, default="default",
                   help="how much work the approximate steps (tessellation, resampling, ...) may take")
    p.add_argument("--set", dest="sets", action="append", metavar="NAME=VALUE",
                   help="override one accuracy knob: " + ", ".join(sorted(KNOBS)))


def main(argv: list[str] | None = None) -> int:
    """Run one command; its exit status."""
    try:
        code = _main(argv)
        sys.stdout.flush()  # inside the try: a closed pipe is found here, not in the interpreter's exit
        return code
    except BrokenPipeError:
        # The reader of stdout has gone (`transpiler formats | head -1`): it had what it wanted, so exit
        # quietly. stdout goes to devnull so the interpreter's own flush at exit does not fail again (Python
        # docs, signal module, "Note on SIGPIPE").
        import os

        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0


def _main(argv: list[str] | None) -> int:
    words = sys.argv[1:] if argv is None else argv
    args = _parser(words[0] if words and words[0] in _COMMANDS else None).parse_args(argv)
    try:
        if args.command == "formats":
            for f in formats.FORMATS.values():
                ways = "/".join(w for w, fn in (("read", f.read), ("write", f.write)) if fn is not None)
                print(f"{f.id}\t{ways}\t{f.description}")
            return 0
        if args.command == "converters":
            return _converters(args.names)
        if args.command == "support":
            from . import support

            if args.markdown:
                sys.stdout.write(support.markdown())
            else:
                print(support.text(args.from_format, args.to))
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
        if getattr(args, "rules", None) is not None:
            import os

            from .resources import RULES_ENV

            if not args.rules.is_dir():
                print(f"transpiler: error: {args.rules}: not a directory", file=sys.stderr)
                return 2
            os.environ[RULES_ENV] = str(args.rules.resolve())
        if args.command == "verify":
            return _verify(args)
        return _convert(args)
    except KeyboardInterrupt:
        print("transpiler: interrupted", file=sys.stderr)
        return 1


def _convert(args: argparse.Namespace) -> int:
    from .api import convert

    settings = _accuracy_settings(args)
    if settings is None:
        return 2
    problem = _report_problem(args.report) if args.report else None
    if problem:  # checked before anything is written: a report that cannot be written fails the whole run
        print(f"transpiler: error: {problem}", file=sys.stderr)
        return 1
    if args.jobs < 1:
        print("transpiler: error: --jobs must be positive", file=sys.stderr)
        return 2
    if args.input.is_dir():
        return _convert_folder(args, settings)
    existed = args.output.is_dir()
    from .progress import Bar, showing

    try:
        with showing(Bar(enabled=not args.quiet)):
            path, report = convert(args.input, args.output, args.to, from_format=args.from_format,
                                   strict=args.strict, missing_assets=args.missing_assets,
                                   allow_outside_assets=args.allow_outside_assets, tessellation=args.tessellation,
                                   envmap_resolution=args.envmap_resolution,
                                   envmap_supersample=args.envmap_supersample, accuracy=args.accuracy,
                                   settings=settings, max_input_size=args.max_input_size,
                                   overwrite=args.overwrite, rules=args.rules)
    except Exception as exc:  # noqa: BLE001 - every failure is one line (_error_line)
        return _error_line(exc, args.input, "converting")
    if args.report:
        try:
            args.report.parent.mkdir(parents=True, exist_ok=True)
            report.write_json(args.report)
        except OSError as exc:
            print(f"transpiler: error: {args.report}: {exc.strerror or exc} (the scene was written: {path})",
                  file=sys.stderr)
            return 1
    if not args.quiet:
        print(report.summary(), file=sys.stderr)
        if args.verbose:
            print("\n".join(report.entry_lines()), file=sys.stderr)
        print(f"wrote {path}" + (f" (added to the existing folder {args.output})" if existed else ""),
              file=sys.stderr)
    return 0


def _convert_folder(args: argparse.Namespace, settings: dict) -> int:
    """`convert DIR`: every scene under DIR into a folder of OUTDIR each, `--jobs` processes at once; a table of
    one row a scene and the count on stdout; exit 1 when one failed."""
    import json

    from .batch import convert_many, plan, table

    if not plan(args.input, args.output):
        print(f"transpiler: error: {args.input}: no scene found in this folder (.pbrt, .lxs with WorldBegin, "
              ".xml with <scene, .cfg with scene.file)", file=sys.stderr)
        return 1
    options = dict(from_format=args.from_format, strict=args.strict, missing_assets=args.missing_assets,
                   allow_outside_assets=args.allow_outside_assets, tessellation=args.tessellation,
                   envmap_resolution=args.envmap_resolution, envmap_supersample=args.envmap_supersample,
                   accuracy=args.accuracy, settings=settings, max_input_size=args.max_input_size,
                   overwrite=args.overwrite, rules=args.rules)
    if args.jobs > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=args.jobs) as pool:
            rows = convert_many(args.input, args.to, args.output, executor=pool, **options)
    else:
        rows = convert_many(args.input, args.to, args.output, **options)
    print(table(rows))
    if args.verbose:
        for r in rows:
            if r.report is not None:
                print(r.report.summary(), file=sys.stderr)
    if args.report:
        try:
            args.report.parent.mkdir(parents=True, exist_ok=True)
            args.report.write_text(json.dumps({"scenes": [r.to_dict() for r in rows]}, indent=1) + "\n",
                                   encoding="utf-8")
        except OSError as exc:
            print(f"transpiler: error: {args.report}: {exc.strerror or exc}", file=sys.stderr)
            return 1
    return 1 if any(not r.ok for r in rows) else 0


def _report_problem(report: Path) -> str | None:
    """Why --report FILE cannot be written (a folder, or below a file), or None."""
    if report.is_dir():
        return f"--report {report}: is a folder, not a file"
    for anc in report.parents:
        if anc.exists():
            return None if anc.is_dir() else f"--report {report}: {anc} is not a folder"
    return None


def _verify(args: argparse.Namespace) -> int:
    from .verify.settings import parse_size

    try:
        width, height = parse_size(args.size) if args.size else (None, None)
    except ValueError as exc:
        print(f"transpiler: error: {exc}", file=sys.stderr)
        return 2
    if args.seeds is not None and args.seeds < 2:
        print("transpiler: error: --seeds must be at least 2 (the verdict needs the spread between renders)",
              file=sys.stderr)
        return 2
    if args.spp is not None and args.spp < 1 or args.jobs < 1 or not 0 < args.tolerance < 1:
        print("transpiler: error: --spp and --jobs must be positive and --tolerance in (0, 1)", file=sys.stderr)
        return 2
    settings = _accuracy_settings(args)
    if settings is None:
        return 2
    options = dict(width=width, height=height, spp=args.spp, pbrt=args.pbrt, pbrt3=args.pbrt3, tolerance=args.tolerance,
                   show_progress=not args.quiet,
                   convert_options={"allow_outside_assets": args.allow_outside_assets, "accuracy": args.accuracy,
                                    "settings": settings})
    try:
        if args.input.is_dir():
            from .verify.run import EXIT, table, verify_folder

            if args.reference:
                print("transpiler: error: --reference takes one scene, not a folder", file=sys.stderr)
                return 2
            results = verify_folder(args.input, args.to, args.output, jobs=args.jobs, seeds=args.seeds, **options)
            print(table(results))
            return max((EXIT[r.verdict] for r in results), default=0)
        from .verify.run import verify

        result = verify(args.input, args.to, args.output, from_format=args.from_format, reference=args.reference,
                        seeds=args.seeds, **options)
    except Exception as exc:  # noqa: BLE001 - every failure is one line (_error_line)
        return _error_line(exc, args.input, "verifying")
    print(result.reason if result.reason.startswith(result.verdict) else f"{result.verdict}: {result.reason}")
    c = result.comparison
    if c is not None:
        print(f"  mean RGB source {_rgb(c.mean_source)}, converted {_rgb(c.mean_converted)}; relMSE {c.relmse:.5f}; "
              f"{c.significant_pixels} of {c.pixels} pixels differ significantly")
        print(f"  wrote {result.picture} and {Path(args.output) / 'verify.json'}")
    return result.exit_code


def _rgb(v) -> str:
    return "(" + ", ".join(f"{x:.4f}" for x in v) + ")"


def _error_line(exc: Exception, input: Path, doing: str) -> int:
    """Report a failed command as one line on stderr (located where the error knows where); exit 1."""
    from .errors import StrictError, TranspileError

    if isinstance(exc, StrictError) and exc.message.startswith("strict:"):
        exc.message = "--" + exc.message  # the API's "strict:" is the command line's flag
    if isinstance(exc, TranspileError):
        if exc.loc is None:
            exc.loc = _default_loc(input)
        print(f"transpiler: error: {exc}", file=sys.stderr)
    elif isinstance(exc, OSError):
        print(f"transpiler: error: {exc.filename or input}: {exc.strerror or exc}", file=sys.stderr)
    else:  # a bug: still one line, never a traceback
        print(f"transpiler: internal error {doing} {input}: {type(exc).__name__}: {exc}", file=sys.stderr)
    return 1


def _default_loc(path: Path):
    from .errors import Loc

    return Loc(str(path))


if __name__ == "__main__":
    sys.exit(main())
