"""Strict YAML reading and field checking shared by graph and scenario files.

Duplicate keys are errors (PyYAML silently keeps the last one), unknown keys are errors (a typo
such as ``gamam`` must not be ignored), and every message names the file and the field.

Work is bounded on any input: files are read through :func:`netmrac.base.files.read_input_text`
(regular files of at most :data:`~netmrac.base.files.MAX_TEXT_BYTES`) and parsed by LibYAML's C
parser where PyYAML has it, nesting is limited to :data:`MAX_NESTING` levels, aliases may add
at most :data:`MAX_ALIAS_VALUES` values (a "billion laughs" alias bomb is refused before it is
built) and may not refer to a node that contains them, integers past Python's digit limit and
strings holding control characters or lone surrogates are one error, and messages quote values
through :func:`netmrac.base.errors.quote` (at most 60 characters). :func:`parse_json` holds
JSON texts (params values, a bag's metadata) to the same rules.
"""
from __future__ import annotations

import json
import math
import re
import sys
from pathlib import Path
from typing import Any, Iterable, Mapping

import yaml

from netmrac.base.errors import QUOTE_LIMIT, ConfigError, quote
from netmrac.base.files import read_input_text

MAX_NESTING = 64
"""Deepest nesting of lists and mappings a YAML input may have (netmrac files use < 6)."""

MAX_ALIAS_VALUES = 10_000
"""Most values that aliases (``*name``) may add to a document once expanded."""


class _CheckedDocument:
    """Checks a composed document (alias expansion, recursion, depth) before building it."""

    def construct_document(self, node):  # noqa: ANN001 - PyYAML's signature
        _check_expansion(node)
        return super().construct_document(node)


class _StrictLoader(_CheckedDocument, yaml.SafeLoader):
    """SafeLoader that rejects duplicate and unhashable keys, deep nesting and alias bombs
    (the pure-Python parser, used where PyYAML has no LibYAML: depth is checked while
    composing, before Python's recursion limit)."""

    _depth = 0

    def compose_node(self, parent, index):  # noqa: ANN001 - PyYAML's signature
        self._depth += 1
        try:
            if self._depth > MAX_NESTING:
                raise yaml.composer.ComposerError(
                    None, None, f"nests deeper than {MAX_NESTING} levels",
                    self.peek_event().start_mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1



def _check_expansion(root: yaml.Node) -> None:
    """Refuse a document whose aliases expand to more than :data:`MAX_ALIAS_VALUES` extra
    values, or refer to a node that contains them (``&a [*a]``: a recursive document)."""
    expanded: dict[int, int] = {}
    distinct: set[int] = set()
    entered: set[int] = set()          # nodes whose subtree is being walked: the current path
    stack: list[tuple[yaml.Node, bool, int]] = [(root, False, 1)]
    while stack:                       # post-order walk of the node graph, each node once
        node, done, depth = stack.pop()
        if id(node) in expanded:
            continue
        if depth > MAX_NESTING:        # the C parser's own limit is 1000 levels
            raise yaml.composer.ComposerError(
                None, None, f"nests deeper than {MAX_NESTING} levels", node.start_mark)
        if not done and id(node) in entered:
            raise yaml.composer.ComposerError(
                None, None, "an alias refers to a node that contains it (a recursive "
                "document)", node.start_mark)
        children = [] if isinstance(node, yaml.ScalarNode) else (
            [n for pair in node.value for n in pair] if isinstance(node, yaml.MappingNode)
            else list(node.value))
        if done or not children:
            entered.discard(id(node))
            distinct.add(id(node))
            expanded[id(node)] = 1 + sum(expanded.get(id(c), 1) for c in children)
            if expanded[id(node)] - len(distinct) > MAX_ALIAS_VALUES:
                raise yaml.composer.ComposerError(
                    None, None, f"its aliases expand to more than {MAX_ALIAS_VALUES} values",
                    node.start_mark)
            continue
        entered.add(id(node))
        stack.append((node, True, depth))
        for child in children:
            key = id(child)
            if key in expanded:
                continue
            if type(child) is yaml.ScalarNode:     # a leaf: counted here, not walked
                expanded[key] = 1
                distinct.add(key)
            else:
                stack.append((child, False, depth + 1))


def _construct_mapping(loader: _StrictLoader, node: yaml.MappingNode, deep: bool = False) -> dict:
    mapping: dict = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)   # a list key complete, for its message
        try:
            hash(key)
        except TypeError:
            raise yaml.constructor.ConstructorError(
                None, None, f"a key is {type(key).__name__} {quote(key)}, which cannot be a key",
                key_node.start_mark) from None
        if key in mapping:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {quote(key)}", key_node.start_mark)
        mapping[key] = loader.construct_object(value_node, deep=deep)
    return mapping


def _construct_unknown(loader: _StrictLoader, node: yaml.Node):
    """A node whose tag has no constructor: a merge key ``<<`` or a foreign tag, one line in
    netmrac's words (PyYAML's is "could not determine a constructor for the tag ...")."""
    if node.tag == "tag:yaml.org,2002:merge":
        problem = "a merge key (<<) is not expanded by netmrac: write the keys out"
    else:
        problem = f"the tag {quote(node.tag)} is not read by netmrac (plain YAML only: " \
                  "mappings, lists, text, numbers, true/false)"
    raise yaml.constructor.ConstructorError(None, None, problem, node.start_mark)


def _construct_int(loader: _StrictLoader, node: yaml.ScalarNode) -> int:
    """An integer, or one YAML error for one too long to convert (Python's 4300 digits)."""
    try:
        return yaml.constructor.SafeConstructor.construct_yaml_int(loader, node)
    except ValueError:
        raise yaml.constructor.ConstructorError(
            None, None, f"an integer of {len(node.value)} characters is too long to read "
            f"(at most {sys.get_int_max_str_digits()} digits)", node.start_mark) from None


def _construct_str(loader: _StrictLoader, node: yaml.ScalarNode) -> str:
    """A string, or one YAML error if an escape made it hold a control character or a lone
    surrogate (neither is text a file name, a node name or a terminal line can carry)."""
    value = loader.construct_scalar(node)
    bad = bad_character(value)
    if bad is not None:
        raise yaml.constructor.ConstructorError(
            None, None, f"a string holds {bad}", node.start_mark)
    return value


_NOT_TEXT = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\x7f-\x9f\ud800-\udfff]")


def bad_character(text: str) -> str | None:
    """What ``text`` holds that is not printable text (a control character other than tab,
    newline and carriage return, or a lone surrogate), for a message; None if nothing."""
    found = _NOT_TEXT.search(text)
    if found is None:
        return None
    code = ord(found.group())
    kind = "a lone surrogate" if code >= 0xD800 else "the control character"
    return f"{kind} U+{code:04X}"


if yaml.__with_libyaml__:
    class _StrictCLoader(_CheckedDocument, yaml.CSafeLoader):
        """The same strict loader on LibYAML's C parser (about 10x faster on a large file;
        its own nesting limit is 1000 levels, and :func:`_check_expansion` applies
        MAX_NESTING)."""
else:
    _StrictCLoader = _StrictLoader

for _loader in {_StrictLoader, _StrictCLoader}:
    _loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
    _loader.add_constructor("tag:yaml.org,2002:int", _construct_int)
    _loader.add_constructor("tag:yaml.org,2002:str", _construct_str)
    _loader.add_constructor(None, _construct_unknown)
    # YAML 1.1 reads 1e-3 (no dot) as text; users write it as a number, so resolve it as one.
    _loader.add_implicit_resolver(
        "tag:yaml.org,2002:float",
        re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
        list("-+0123456789"))


def parse_yaml(text: str, source: str) -> Any:
    """Parse YAML text strictly; a syntax error or duplicate key becomes one ConfigError line.

    Also one line: an unhashable key, nesting deeper than :data:`MAX_NESTING`, aliases
    expanding to more than :data:`MAX_ALIAS_VALUES` values.
    """
    try:
        return yaml.load(text, Loader=_StrictCLoader)  # noqa: S506 - SafeLoader subclass
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "?"
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        if "maximum nesting depth" in problem:         # LibYAML's limit, deeper than ours
            problem = f"nests deeper than {MAX_NESTING} levels"
        raise ConfigError(source, "", f"is not valid YAML at {where}: {problem}",
                          "a YAML mapping without duplicate keys") from None
    except RecursionError:           # a construction path deeper than the nesting check saw
        raise ConfigError(source, "", "nests too deeply to be read",
                          f"YAML nested at most {MAX_NESTING} levels") from None


def parse_json(text: str, source: str, field: str = "", allowed: str = "JSON text") -> Any:
    """Parse JSON text (a params value, a bag's metadata or attachment) with the bounds of
    :func:`parse_yaml`: nesting too deep for the parser, bad syntax, or a string holding a
    control character or a lone surrogate (``"\\ud800"``) is one ConfigError line."""
    try:
        data = json.loads(text)
    except RecursionError:
        raise ConfigError(source, field, "nests too deeply to be read",
                          f"JSON nested at most {MAX_NESTING} levels") from None
    except ValueError as exc:
        raise ConfigError(source, field, f"is not JSON ({str(exc)[:80]})", allowed) from None
    stack, seen = [(data, 0)], 0
    while stack:
        value, depth = stack.pop()
        seen += 1
        if depth > MAX_NESTING:
            raise ConfigError(source, field, f"nests deeper than {MAX_NESTING} levels",
                              f"JSON nested at most {MAX_NESTING} levels")
        if isinstance(value, str) and (bad := bad_character(value)) is not None:
            raise ConfigError(source, field, f"holds {bad}", "printable text")
        if isinstance(value, dict):
            stack.extend((v, depth + 1) for pair in value.items() for v in pair)
        elif isinstance(value, list):
            stack.extend((v, depth + 1) for v in value)
    return data


def read_yaml(path: str | Path, what: str) -> tuple[Any, str]:
    """Read a YAML file; return (data, text).

    The file must be a regular file of at most :data:`~netmrac.base.files.MAX_TEXT_BYTES`
    (see :func:`netmrac.base.files.read_input_text`); anything else is one ConfigError line.
    """
    text = read_input_text(path, what)
    return parse_yaml(text, str(path)), text


class Fields:
    """Typed access to one mapping of a YAML document, for messages that name the field.

    Parameters
    ----------
    data : Any
        The value found at ``path`` (must be a mapping).
    source : str
        The file name, used in every message.
    path : str
        Dotted path of this mapping inside the file ("" for the top level).
    allowed : iterable of str
        Every key this mapping may hold; anything else is rejected.
    """

    def __init__(self, data: Any, source: str, path: str, allowed: Iterable[str]):
        self.source, self.path, self.allowed = source, path, tuple(allowed)
        if not isinstance(data, Mapping):
            raise ConfigError(source, path or "(top level)",
                              f"must be a mapping, got {describe(data)}",
                              "keys " + ", ".join(self.allowed))
        self.data = dict(data)
        unknown = [k for k in self.data if k not in self.allowed]
        if unknown:
            raise ConfigError(source, self.field(str(unknown[0])), "is not a known key",
                              ", ".join(self.allowed))

    def field(self, key: str) -> str:
        """Dotted name of ``key`` inside this mapping (a user's long key cut to 60 characters)."""
        key = str(key) if len(str(key)) <= QUOTE_LIMIT else str(key)[:QUOTE_LIMIT - 1] + "…"
        return f"{self.path}.{key}" if self.path else key

    def has(self, key: str) -> bool:
        return key in self.data

    def error(self, key: str, problem: str, allowed: str | None = None) -> ConfigError:
        return ConfigError(self.source, self.field(key), problem, allowed)

    def raw(self, key: str, default: Any = ...) -> Any:
        if key not in self.data:
            if default is ...:
                raise self.error(key, "is missing", "see the format in the README")
            return default
        return self.data[key]

    def sub(self, key: str, allowed: Iterable[str], default: Any = ...) -> "Fields":
        return Fields(self.raw(key, default), self.source, self.field(key), allowed)

    def number(self, key: str, default: Any = ..., *, low: float | None = None,
               high: float | None = None, low_open: bool = False) -> float:
        """A finite real number in [low, high] (or (low, high] with ``low_open``)."""
        value = self.raw(key, default)
        return check_number(value, self.source, self.field(key), low=low, high=high,
                            low_open=low_open)

    def integer(self, key: str, default: Any = ..., *, low: int | None = None) -> int:
        value = self.raw(key, default)
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(key, f"must be an integer, got {describe(value)}",
                             "an integer" + (f" >= {low}" if low is not None else ""))
        if low is not None and value < low:
            raise self.error(key, f"is {quote(value)}", f"an integer >= {low}")
        return value

    def text(self, key: str, default: Any = ..., *, choices: Iterable[str] | None = None) -> str:
        value = self.raw(key, default)
        if not isinstance(value, str):
            raise self.error(key, f"must be text, got {describe(value)}",
                             " | ".join(choices) if choices is not None else "text")
        if choices is not None and value not in tuple(choices):
            raise self.error(key, f"is {quote(value)}", " | ".join(choices))
        return value

    def numbers(self, key: str, default: Any = ..., *, min_len: int = 1) -> list[float]:
        value = self.raw(key, default)
        return check_numbers(value, self.source, self.field(key), min_len=min_len)


def check_number(value: Any, source: str, field: str, *, low: float | None = None,
                 high: float | None = None, low_open: bool = False) -> float:
    """Return ``value`` as float when it is a finite number within the bounds, else raise."""
    bounds = []
    if low is not None:
        bounds.append(f"{'>' if low_open else '>='} {low:g}")
    if high is not None:
        bounds.append(f"<= {high:g}")
    wanted = "a finite number" + (" " + " and ".join(bounds) if bounds else "")
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(source, field, f"must be a number, got {describe(value)}", wanted)
    if isinstance(value, int) and abs(value) > _FLOAT_MAX_INT:
        raise ConfigError(source, field, f"is out of range ({quote(value)})",
                          wanted + ", at most 1.8e308 in magnitude")
    value = float(value)
    if not math.isfinite(value):
        raise ConfigError(source, field, f"is {value}", wanted)
    if (low is not None and (value < low or (low_open and value == low))) or (
            high is not None and value > high):
        raise ConfigError(source, field, f"is {value:g}", "a number " + " and ".join(bounds))
    return value


def check_numbers(value: Any, source: str, field: str, *, min_len: int = 1,
                  **bounds) -> list[float]:
    """A list of at least ``min_len`` finite numbers, each within ``bounds`` (those of
    :func:`check_number`)."""
    if not isinstance(value, list) or len(value) < min_len:
        raise ConfigError(source, field, f"must be a list of at least {min_len} numbers, got "
                          f"{describe(value)}", f"[n1, n2, ...] with at least {min_len} numbers")
    return [check_number(v, source, f"{field}[{k}]", **bounds) for k, v in enumerate(value)]


_FLOAT_MAX_INT = int(sys.float_info.max)


def describe(value: Any) -> str:
    """How a message names a wrong value: ``float 0.5``, ``nothing (null)``, ``dict``."""
    if value is None:
        return "nothing (null)"
    if isinstance(value, bool):
        return f"the boolean {value}"
    if isinstance(value, (int, float, str)):
        return f"{type(value).__name__} {quote(value)}"
    return type(value).__name__
