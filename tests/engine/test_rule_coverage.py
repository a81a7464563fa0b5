"""The test registry of the rule tables (issue 16 item 8): every element rule of rules/*.yaml, in each direction it
can be used, is on exactly one of two committed lists, tests/data/exercised_rules.txt and
tests/data/unexercised_rules.txt, which `python tests/support/rule_coverage.py --write` makes from a recorded run of
the suite (the module docstring there says what "exercised" means and what the recording cannot see).

These checks are cheap and run every time: a rule added to a table and never classified fails here, and so does a
list entry whose rule is gone. Whether the lists are still true takes a recorded run, which this test does not make
(the quick run alone takes minutes): `python tests/support/rule_coverage.py --check` records one and exits 1 when a
rule is unexercised and not on the unexercised list; CI runs the check on the recording of its own test run."""
from __future__ import annotations

from collections import Counter

import rule_coverage as rc

HOW = "run `python tests/support/rule_coverage.py --write` and commit tests/data/*_rules.txt"


def _listed() -> tuple[list[tuple], list[tuple]]:
    return [rc.parse(ln) for ln in rc.read_list(rc.EXERCISED)], [rc.parse(ln) for ln in rc.read_list(rc.UNEXERCISED)]


def test_every_rule_is_on_one_list():
    done, todo = _listed()
    listed = Counter(done + todo)
    missing = [e.text() for e in rc.entries() if e.key not in listed]
    assert not missing, f"rules on neither list ({HOW}):\n" + "\n".join(missing)
    twice = [k for k, n in listed.items() if n > 1]
    assert not twice, f"entries listed twice ({HOW}): {twice}"


def test_every_listed_rule_exists():
    done, todo = _listed()
    current = {e.key for e in rc.entries()}
    stale = [k for k in done + todo if k not in current]
    assert not stale, f"list entries with no such rule ({HOW}): {stale}"


def test_list_lines_read_back():
    for e in rc.entries():
        assert rc.parse(e.text()) == e.key, e.text()
