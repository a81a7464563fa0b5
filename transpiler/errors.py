"""Errors that carry a source location, so the CLI can print one located line."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Loc:
    """A position in a source file; line and column are 1-based (0 = unknown)."""

    file: str
    line: int = 0
    col: int = 0

    def __str__(self) -> str:
        if self.line:
            return f"{self.file}:{self.line}:{self.col or 1}"
        return self.file

    @classmethod
    def of(cls, path: str | Path, line: int = 0, col: int = 0) -> "Loc":
        return cls(str(path), line, col)


class TranspileError(Exception):
    """Any failure the user should see as one line: `file:line:col: message`."""

    def __init__(self, message: str, loc: Loc | None = None):
        super().__init__(message)
        self.message = message
        self.loc = loc

    def __str__(self) -> str:
        return f"{self.loc}: {self.message}" if self.loc else self.message


class ParseError(TranspileError):
    """The input's syntax is wrong (truncated file, bad token, malformed XML)."""


class ConversionError(TranspileError):
    """The input parsed but cannot be converted (unknown reference, --strict violation)."""


class StrictError(ConversionError):
    """A strict conversion met an approximation or a drop; `entries` holds every one (the report's Entry)."""

    def __init__(self, message: str, loc: Loc | None = None, entries: list | None = None):
        super().__init__(message, loc)
        self.entries = entries or []


class UnknownFormat(TranspileError, KeyError):
    """A format id that transpiler does not know; the message lists the known ones. A KeyError too, as
    `formats.get` raised before."""

    __str__ = TranspileError.__str__


class RuleError(TranspileError):
    """A rule table is invalid (schema violation, unknown converter)."""


class MissingAsset(ConversionError):
    """A file the scene references does not exist."""
