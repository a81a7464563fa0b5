"""Where rule tables, templates and schemas live at run time.

In a source checkout they are the top-level `rules/` and `templates/`; in an
installed wheel they are copied into `transpiler/data/` by setup.py. Looking
in the package first would break editable installs, so the source tree wins
when it is there.
"""
from __future__ import annotations

import functools
import os
from contextlib import contextmanager
from contextvars import ContextVar
from pathlib import Path
from typing import Iterator

#: Environment variable naming a rules/ directory to use instead of the bundled one (`--rules DIR`):
#: for trying edited rule tables without touching the installed package.
RULES_ENV = "TRANSPILER_RULES"
_PKG = Path(__file__).resolve().parent
#: The rules folder of the running load/save (`rules=` in the API), which wins over RULES_ENV.
_RULES: ContextVar[Path | None] = ContextVar("transpiler_rules", default=None)


@functools.lru_cache(maxsize=None)
def _find(name: str) -> Path:
    """The bundled `name/` folder (found once per process: the domain table asks for the rules folder per value)."""
    for candidate in (_PKG.parent / name, _PKG / "data" / name):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(f"cannot find the {name}/ directory of transpiler")


def rules_dir() -> Path:
    """The rule tables in use: the API's `rules=` folder, else $TRANSPILER_RULES (`--rules DIR`), else the bundled."""
    chosen = _RULES.get()
    if chosen is not None:
        return chosen
    override = os.environ.get(RULES_ENV)
    if override:
        return Path(override)
    return _find("rules")


@contextmanager
def using_rules(directory: str | os.PathLike | None) -> Iterator[None]:
    """Read rule tables from `directory` inside the block (None: leave the choice as it is)."""
    if directory is None:
        yield
        return
    token = _RULES.set(Path(directory).resolve())
    try:
        yield
    finally:
        _RULES.reset(token)


def docs_dir() -> Path:
    """The documentation shipped with transpiler (docs/canonical.md: the canonical tree's conventions)."""
    return _find("docs")


def templates_dir() -> Path:
    return _find("templates")


def schemas_dir() -> Path:
    return _PKG / "schemas"
