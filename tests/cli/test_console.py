"""The command's entry point keeps OpenBLAS on one thread unless the caller set it, and runs the CLI."""
import os
import subprocess
import sys


def _child(env_extra: dict) -> str:
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"} | env_extra
    code = ("import os, sys; sys.argv = ['transpiler', 'formats']; from transpiler.console import main; "
            "rc = main(); print('BLAS=' + os.environ.get('OPENBLAS_NUM_THREADS', '')); sys.exit(rc)")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout
    assert "pbrt-v4" in out  # the CLI ran
    return out.strip().splitlines()[-1]


def test_one_blas_thread_by_default():
    assert _child({}) == "BLAS=1"


def test_the_callers_setting_wins():
    assert _child({"OPENBLAS_NUM_THREADS": "2"}) == "BLAS=2"


def _parse(parser, words: list[str], capsys) -> tuple[int, str, str]:
    try:
        parser.parse_args(words)
        code = 0
    except SystemExit as exc:
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


def test_a_commands_own_parser_parses_and_words_errors_as_the_whole_one(capsys):
    """The CLI builds only the parser of the command it is given; help, usage errors and parsed values are
    those of the full parser."""
    import pytest

    from transpiler import cli

    cases = [["--help"], [], ["--to", "bogus", "-o", "o", "x.pbrt"], ["x.pbrt", "--to", "pbrt-v4"],
             ["x.pbrt", "--to", "pbrt-v4", "-o", "out", "--max-input-size", "3Q"], ["--bogus"]]
    for name in cli._COMMANDS:
        for words in cases:
            full = _parse(cli._parser(), [name, *words], capsys)
            own = _parse(cli._parser(name), [name, *words], capsys)
            assert own == full, (name, words)
        assert full[0] == 2 or name in ("formats", "converters", "lint"), (name, full)
    args = cli._parser("convert").parse_args(["convert", "s.pbrt", "--to", "mitsuba-3", "-o", "out", "-q"])
    assert (args.command, args.to, args.quiet, args.jobs) == ("convert", "mitsuba-3", True, 1)
    with pytest.raises(SystemExit):
        cli._parser("convert").parse_args(["verify", "s.pbrt"])  # another command's words are refused
