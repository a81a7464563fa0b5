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

    @classmethod
    def parse(cls, text: "str | Loc | None") -> "Loc | None":
        """A Loc from its printed form `file:line:col` (a canonical element's `loc`); None for None."""
        if text is None or isinstance(text, Loc):
            return text
        parts = str(text).rsplit(":", 2)
        if len(parts) == 3 and parts[1].isdigit():
            return cls(parts[0], int(parts[1]), int(parts[2]) if parts[2].isdigit() else 0)
        if len(parts) >= 2 and parts[-1].isdigit():
            head = str(text).rsplit(":", 1)
            return cls(head[0], int(head[1]))
        return cls(str(text))

    @classmethod
    def of_element(cls, e: dict) -> "Loc | None":
        """The location of a canonical element, from its `loc` (`file:line:col`); None when it has none."""
        src = e.get("loc")
        if not src:
            return None
        head, _, col = str(src).rpartition(":")
        file, _, line = head.rpartition(":")
        return cls(file, int(line), int(col)) if line.isdigit() and col.isdigit() else cls(str(src))


class TranspileError(Exception):
    """Any failure the user should see as one line: `file:line:col: message`."""

    def __init__(self, message: str, loc: Loc | None = None):
        super().__init__(message)
        self.message = message
        self.loc = loc

    def __str__(self) -> str:
        return one_line(f"{self.loc}: {self.message}" if self.loc else self.message)


_MAX_MESSAGE = 400


def one_line(text: str) -> str:
    """`text` as one printable line: control characters (a newline in a quoted name) escaped, and cut to
    400 characters, so that an error is always the one line the CLI promises (README, Command line)."""
    if not text.isprintable():
        text = "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)
    return text if len(text) <= _MAX_MESSAGE else text[:_MAX_MESSAGE - 3] + "..."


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
