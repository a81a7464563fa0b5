"""Output is byte-identical to the recorded outputs (tests/data/output_hashes.json.gz, written by
tests/support/record_outputs.py): every sample and every listed corpus scene, converted to each of the six targets in a
fresh process, writes files with the recorded SHA-256 digests, by relative path, and the same report entries.

The samples run in the quick run; the corpus cases are marked slow (about a minute or two on two shared cores)
and skip with a reason when ../shared/corpus is absent. After a change that is meant to change output, record
again with `python tests/support/record_outputs.py` and say in the commit why the output changed."""
from __future__ import annotations

import pytest

from conftest import CORPUS, or_skip
from record_outputs import RECORD, Case, cases, differences, load_record, record

SAMPLES = cases(include_corpus=False)
CORPUS_CASES = [c for c in cases(include_corpus=True) if c.corpus]


@pytest.fixture(scope="module")
def recorded() -> dict:
    if not RECORD.exists():
        pytest.fail(f"{RECORD} is missing: run `python tests/support/record_outputs.py` on the code before the change")
    return load_record(RECORD)


@pytest.fixture(scope="module")
def sample_results() -> dict:
    return record(SAMPLES, jobs=2)


@pytest.fixture(scope="module")
def corpus_results() -> dict:
    return record(CORPUS_CASES, jobs=2)


def _check(case: Case, recorded: dict, results: dict) -> None:
    assert case.label in recorded, (f"{case.label} is not in {RECORD.name}: record it with "
                                    "`python tests/support/record_outputs.py`")
    diff = differences(recorded[case.label], results[case.label])
    assert not diff, f"{case.label}: output changed:\n" + "\n".join(diff)


@pytest.mark.parametrize("case", SAMPLES, ids=lambda c: c.label)
def test_sample_output_is_unchanged(case: Case, recorded, sample_results):
    _check(case, recorded, sample_results)


@pytest.mark.slow
@pytest.mark.parametrize("case", or_skip(CORPUS_CASES if CORPUS.exists() else []),
                         ids=lambda c: c.label if c else "no-corpus")
def test_corpus_output_is_unchanged(case: Case, recorded, request):
    if not case.path.exists():
        pytest.skip(f"{case.path} is absent")
    _check(case, recorded, request.getfixturevalue("corpus_results"))


def test_every_recorded_case_is_still_listed(recorded):
    """A case dropped from the lists in record_outputs.py would stop being guarded without a failure."""
    listed = {c.label for c in cases(include_corpus=True)}
    assert set(recorded) == listed, f"recorded but not listed: {sorted(set(recorded) - listed)}; " \
                                    f"listed but not recorded: {sorted(listed - set(recorded))}"
