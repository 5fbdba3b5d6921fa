"""Errors raised at the edge of netmrac, and the one way command-line tools report them.

Every rejection of user input is a :class:`ConfigError` whose message is one line naming the
file, the field, what is wrong and what is allowed. Command-line entry points wrap their
``main`` with :func:`run_cli`, which prints that line and exits with code 2 (no traceback).
"""
from __future__ import annotations

import sys
from typing import Any, Callable

QUOTE_LIMIT = 60
"""Most characters of a user's value quoted into a message (a hostile value may be huge)."""


def quote(value: Any, limit: int = QUOTE_LIMIT) -> str:
    """``repr(value)`` cut to ``limit`` characters with ``…``, at a cost bounded by ``limit``.

    Containers are quoted item by item until ``limit`` characters are reached, so that an
    alias bomb, a 5000-deep list or a gigabyte string costs nothing to quote.
    """
    text = _quote(value, max(limit, 8), 0)
    return text if len(text) <= limit else text[:limit - 1] + "…"


def _quote(value: Any, budget: int, depth: int) -> str:
    if depth > 20 or budget <= 0:
        return "..."
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 128:
        return f"an integer of about {int(value.bit_length() * 0.30103)} digits"
    if isinstance(value, (str, bytes)):
        return repr(value[:budget + 2])
    if isinstance(value, (list, tuple, dict, set, frozenset)):
        open_, close = {list: "[]", tuple: "()"}.get(type(value), "{}")
        parts: list[str] = []
        used = 2
        items = value.items() if isinstance(value, dict) else value
        for item in items:
            if used >= budget:
                parts.append("...")
                break
            if isinstance(value, dict):
                key = _quote(item[0], budget - used, depth + 1)
                part = f"{key}: {_quote(item[1], budget - used - len(key), depth + 1)}"
            else:
                part = _quote(item, budget - used, depth + 1)
            parts.append(part)
            used += len(part) + 2
        return open_ + ", ".join(parts) + close
    try:
        return repr(value)[:budget + 2]
    except Exception:  # noqa: BLE001 - a hostile __repr__ must not replace the message
        return f"a {type(value).__name__}"


def _escape(ch: str) -> str:
    return {"\n": "\\n", "\r": "\\r", "\t": "\\t"}.get(ch) or (
        f"\\x{ord(ch):02x}" if ord(ch) < 0x100 else f"\\u{ord(ch):04x}" if ord(ch) < 0x10000
        else f"\\U{ord(ch):08x}")


def one_line(text: Any) -> str:
    """``text`` with every character that is not printable on one line escaped (``\\n``,
    ``\\x1b``, ``\\u202e`` for a bidi override, a lone surrogate); printable text, accents and
    symbols included, is unchanged (docs/security.md, "User text")."""
    text = str(text)
    if text.isprintable():
        return text
    return "".join(ch if ch.isprintable() else _escape(ch) for ch in text)


def _cut(text: str, limit: int) -> str:
    """``text`` on one line (:func:`one_line`), cut to ``limit`` characters with ``…``."""
    text = one_line(text)
    return text if len(text) <= limit else text[:limit - 1] + "…"


class NetmracError(Exception):
    """Base class of every error netmrac reports to a user.

    ``exit_code`` is what a command exits with after printing the one-line message.

    Examples
    --------
    >>> import netmrac as nm
    >>> try:
    ...     nm.load_scenario("no_such_scenario")
    ... except nm.NetmracError as error:
    ...     print(type(error).__name__, error.exit_code)
    ConfigError 2
    """

    exit_code = 2


class ConfigError(NetmracError):
    """A bad file, field or parameter.

    Parameters
    ----------
    source : str
        The file (or ``"--option"`` / ``"ros-params"``) the value came from.
    field : str
        Dotted path of the offending field, e.g. ``"agents.3.plant.den"``.
    problem : str
        What is wrong, e.g. ``"is not monic (leading coefficient 2)"``.
    allowed : str, optional
        What would be accepted, e.g. ``"a list of numbers starting with 1"``.

    Examples
    --------
    >>> print(ConfigError("s.yaml", "tuner.gamma", "is -1", "a number > 0"))
    s.yaml: tuner.gamma: is -1 (allowed: a number > 0)
    """

    def __init__(self, source: str, field: str, problem: str, allowed: str | None = None):
        # a last guard for values that reached a message unquoted (see quote): one short line
        source, field = _cut(str(source), 200), _cut(str(field), 120)
        problem, allowed = _cut(str(problem), 240), None if allowed is None else _cut(allowed, 240)
        self.source, self.field, self.problem, self.allowed = source, field, problem, allowed
        text = f"{self.source}: {field}: {problem}" if field else f"{self.source}: {problem}"
        if allowed:
            text += f" (allowed: {allowed})"
        super().__init__(text)


class RunError(NetmracError):
    """A run that could not complete: a diverging simulation, a failed or silent node.

    The message names the agent (or node) and the time or round; a command exits with 1.

    Examples
    --------
    >>> import netmrac as nm
    >>> s = nm.load_scenario("paper_m1", duration=5.0).with_(tuner={"gamma": 1e4})
    >>> try:
    ...     nm.simulate(s)
    ... except nm.RunError as error:
    ...     print(str(error).split(": ")[1])
    the run diverged
    """

    exit_code = 1


class NodeFailure(NetmracError):
    """A ROS node ends its run: a silent input, a diverged state, an untrusted sample, bad
    parameters found at run time. The node prints the one line and exits with 3."""

    exit_code = 3


def safe_console() -> None:
    """Make stdout and stderr unable to fail on a character: what the terminal's encoding
    (``PYTHONIOENCODING=ascii``, a C locale) cannot show is written as a backslash escape
    (``\\u03b8`` for θ), instead of a UnicodeEncodeError traceback."""
    for stream in (sys.stdout, sys.stderr):
        reconfigure = getattr(stream, "reconfigure", None)
        if reconfigure is not None and getattr(stream, "errors", "") == "strict":
            try:
                reconfigure(errors="backslashreplace")
            except (ValueError, OSError):      # a closed or detached stream: leave it
                pass


def run_cli(main: Callable[[], int | None]) -> None:
    """Run a command-line ``main`` and turn a :class:`NetmracError` into one line + exit code;
    a missing module of :data:`netmrac.base.extras.PROVIDERS` is one line naming its extra
    (exit code 1)."""
    safe_console()
    try:
        code = main()
    except NetmracError as exc:
        print(f"error: {one_line(exc)}", file=sys.stderr)
        sys.exit(exc.exit_code)
    except ModuleNotFoundError as exc:   # an optional module: one line naming the extra
        from netmrac.base.extras import missing_module_message, program

        message = missing_module_message(exc, program())
        if message is None:
            raise
        print(f"error: {message}", file=sys.stderr)
        sys.exit(1)
    except BrokenPipeError:          # e.g. `simulate.py --json | head`
        sys.stderr.close()
        sys.exit(0)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        sys.exit(130)
    sys.exit(code or 0)
