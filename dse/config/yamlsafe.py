"""Strict, bounded YAML parsing (text in, plain data out; no file access here).

Why not plain ``yaml.safe_load``: it silently keeps the last of two duplicate
keys, accepts ``.nan``/``.inf`` literals, and lets anchors and aliases build
documents whose expansion is exponential (the "billion laughs").  Config
files are small, so we refuse all of these with a clear message.
"""

from __future__ import annotations

import math
from typing import Any

import yaml

from ..errors import InputError

__all__ = ["parse_yaml", "MAX_YAML_BYTES", "MAX_ALIASES", "MAX_DEPTH"]

MAX_YAML_BYTES = 1_000_000   # a config file larger than 1 MB is surely a mistake
MAX_ALIASES = 64             # aliases allowed per document (each may be referenced once)
MAX_DEPTH = 32               # nesting depth of mappings and sequences
MAX_NODES = 200_000          # nodes after alias expansion


class _Loader(yaml.SafeLoader):
    """SafeLoader that counts aliases and rejects duplicate mapping keys.

    Both checks raise InputError (without a source: :func:`parse_yaml` adds it) naming
    the line; a key that is not hashable (a list or a mapping) is refused as well.
    """

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self.alias_count = 0

    def compose_node(self, parent, index):  # noqa: D401 - PyYAML hook
        """Count one more alias (refused past MAX_ALIASES) before composing the node."""
        if self.check_event(yaml.AliasEvent):
            self.alias_count += 1
            if self.alias_count > MAX_ALIASES:
                event = self.peek_event()
                raise InputError(
                    f"more than {MAX_ALIASES} YAML aliases (line {event.start_mark.line + 1}); "
                    "config files must not expand anchors this much")
        return super().compose_node(parent, index)

    def construct_mapping(self, node, deep=False):
        """The mapping, refused when a key appears twice (PyYAML keeps the last)."""
        seen = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            try:
                hash(key)
            except TypeError:
                raise InputError(
                    f"a mapping key must be a plain value (line {key_node.start_mark.line + 1})")
            if key in seen:
                raise InputError(
                    f"duplicate key {key!r} at line {key_node.start_mark.line + 1} "
                    f"(first at line {seen[key] + 1})")
            seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep=deep)


def _check_tree(data: Any) -> None:
    """Reject deep nesting (MAX_DEPTH), a huge expanded size (MAX_NODES values) and
    non-finite floats, walking the parsed tree without recursion."""
    count = 0
    stack = [(data, 1, "")]
    while stack:
        obj, depth, path = stack.pop()
        count += 1
        if count > MAX_NODES:
            raise InputError(f"document has more than {MAX_NODES} values after expanding aliases")
        if depth > MAX_DEPTH:
            raise InputError(f"nested deeper than {MAX_DEPTH} levels", key=path)
        if isinstance(obj, dict):
            for k, v in obj.items():
                stack.append((v, depth + 1, f"{path}.{k}" if path else str(k)))
        elif isinstance(obj, list):
            for i, v in enumerate(obj):
                stack.append((v, depth + 1, f"{path}[{i}]"))
        elif isinstance(obj, float) and not math.isfinite(obj):
            raise InputError("must be a finite number (NaN and infinity are not allowed)",
                             key=path, value=obj)


def parse_yaml(text: str, source: str) -> Any:
    """Parse one YAML document from ``text`` into plain data (mappings, lists, scalars).

    Raises InputError naming ``source`` for malformed YAML (with line and column), a
    character YAML does not allow, a text over MAX_YAML_BYTES, more than MAX_ALIASES
    aliases, a duplicate key, nesting deeper than MAX_DEPTH, or a NaN or infinity.
    """
    if len(text.encode("utf-8", "surrogatepass")) > MAX_YAML_BYTES:
        raise InputError(f"file is larger than {MAX_YAML_BYTES} bytes; not a config file",
                         source=source)
    try:
        loader = _Loader(text)   # the reader already refuses non-printable characters
        try:
            data = loader.get_single_data()
        finally:
            loader.dispose()
    except InputError as exc:
        raise exc.with_source(source) from None
    except yaml.reader.ReaderError as exc:
        raise InputError(f"not a text file: character #x{exc.character:04x} at position "
                         f"{exc.position} is not allowed in YAML", source=source) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "unknown position"
        raise InputError(f"malformed YAML at {where}: {exc.problem}", source=source) from None
    except yaml.YAMLError as exc:
        raise InputError(f"malformed YAML: {exc}", source=source) from None
    except RecursionError:
        raise InputError(f"nested deeper than {MAX_DEPTH} levels", source=source) from None
    try:
        _check_tree(data)
    except InputError as exc:
        raise exc.with_source(source) from None
    return data
