"""Test configuration: the hypothesis profiles, the corpus helpers re-exported from tests/support/corpus.py, and the
rule-coverage recorder (tests/support/rule_coverage.py, on when TRANSPILER_RULE_COVERAGE names a file).

tests/support is on sys.path (`pythonpath` in pyproject.toml), so tests import their helpers by module name
(`import fuzz_scenes`, `from snippets import v3`, `from conftest import CORPUS, need_corpus`)."""
from __future__ import annotations

import os
import sys
from pathlib import Path

from hypothesis import settings

SUPPORT = Path(__file__).resolve().parent / "support"
if str(SUPPORT) not in sys.path:  # pytest started with another rootdir's configuration
    sys.path.insert(0, str(SUPPORT))

import rule_coverage  # noqa: E402
from corpus import CORPUS, ROOT, SCENES, SHARED, corpus_rows, need_corpus, or_skip, write_png8  # noqa: E402

__all__ = ["CORPUS", "ROOT", "SCENES", "SHARED", "corpus_rows", "need_corpus", "or_skip", "write_png8"]

# Property-based tests (tests/properties/test_properties*.py): CI runs a fixed seed and a bounded number of examples;
# TRANSPILER_HYPOTHESIS=thorough runs many more (still derandomized, so a failure reproduces).
settings.register_profile("ci", max_examples=60, derandomize=True, deadline=None, database=None,
                          print_blob=True)
settings.register_profile("thorough", max_examples=2000, derandomize=True, deadline=None, database=None,
                          print_blob=True)
settings.load_profile(os.environ.get("TRANSPILER_HYPOTHESIS", "ci"))


def pytest_configure(config):
    rule_coverage.start(os.environ.get(rule_coverage.ENV))


def pytest_sessionfinish(session, exitstatus):
    rule_coverage.finish()
