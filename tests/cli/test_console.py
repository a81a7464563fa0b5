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
