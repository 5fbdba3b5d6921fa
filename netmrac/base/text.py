"""User text that netmrac prints or writes stays text: one rule for names and one for output.

A name (a scenario's or a graph's ``name``, a run's label) is read only if it is one line of
printable characters: :func:`check_name` refuses a line break, a tab, any other control
character, a Unicode format character (bidi overrides such as U+202E, zero-width joiners),
a line or paragraph separator and a lone surrogate, naming the character. Text that reaches a
terminal, a comment of a generated file or a plot title from elsewhere (a file name, a bag's
run info) goes through :func:`one_line`, which writes each such character as an escape
(``\\n``, ``\\u202e``), so it can never start a new line of YAML, reorder a line on the
terminal or hide characters. Generated files themselves are written by serializers (YAML,
JSON), never by pasting text into syntax.
"""
from __future__ import annotations

import unicodedata
from typing import Any

from netmrac.base.errors import ConfigError, one_line, quote

_NAMES = {"\n": "a line break", "\r": "a carriage return", "\t": "a tab",
          "\u2028": "a line separator", "\u2029": "a paragraph separator"}


def unprintable(text: str, *, lines: bool = False) -> str | None:
    """Words for the first character of ``text`` that is not printable (``lines``: line breaks
    and tabs are allowed), e.g. ``"the format character U+202E (RIGHT-TO-LEFT OVERRIDE)"``;
    None if there is none."""
    for ch in text:
        if ch.isprintable() or (lines and ch in "\n\r\t"):
            continue
        code = f"U+{ord(ch):04X}"
        if ch in _NAMES:
            return f"{_NAMES[ch]} ({code})"
        category = unicodedata.category(ch)
        kind = {"Cf": "the format character", "Cs": "a lone surrogate",
                "Co": "the private-use character", "Cn": "the unassigned character",
                "Zs": "the space character"}.get(category, "the control character")
        name = unicodedata.name(ch, "")
        return f"{kind} {code}" + (f" ({name})" if name else "")
    return None


def check_name(value: Any, source: str, field: str, *, required: bool = True) -> str:
    """``value`` if it is a name: text on one line of printable characters (non-empty when
    ``required``); else one :class:`ConfigError` line naming the character."""
    allowed = "one line of printable text" + (", not empty" if required else "")
    if not isinstance(value, str):
        raise ConfigError(source, field, f"must be text, got {quote(value)}", allowed)
    if required and not value.strip():
        raise ConfigError(source, field, f"is {quote(value)}", allowed)
    bad = unprintable(value)
    if bad is not None:
        raise ConfigError(source, field, f"{quote(value)} holds {bad}", allowed)
    return value


def check_free_text(value: Any, source: str, field: str) -> str:
    """``value`` if it is free text (a ``description``): printable characters, line breaks
    and tabs allowed; else one :class:`ConfigError` line."""
    allowed = "text (a string; line breaks allowed, no control or format characters)"
    if not isinstance(value, str):
        raise ConfigError(source, field, f"must be text, got {quote(value)}", allowed)
    bad = unprintable(value, lines=True)
    if bad is not None:
        raise ConfigError(source, field, f"holds {bad}", allowed)
    return value


__all__ = ["check_free_text", "check_name", "json_text", "one_line", "unprintable"]


def json_text(data: Any, **options: Any) -> str:
    """``json.dumps`` that always gives JSON: a NaN or infinite float (a theta* that is not
    known) is written as ``null``, never as the bare ``NaN`` that JSON parsers refuse."""
    import json
    import math

    def plain(value: Any) -> Any:
        if isinstance(value, float):
            return value if math.isfinite(value) else None
        if isinstance(value, dict):
            return {k: plain(v) for k, v in value.items()}
        if isinstance(value, (list, tuple)):
            return [plain(v) for v in value]
        if hasattr(value, "item") and hasattr(value, "dtype"):      # numpy scalar
            return plain(value.item())
        return value

    return json.dumps(plain(data), allow_nan=False, **options)
