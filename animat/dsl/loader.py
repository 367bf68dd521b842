"""YAML loading that remembers where every node came from.

The file is read with PyYAML's safe loader (no Python tags). The result is plain
Python data plus two maps from a key path to its position: one for the value
and one for the key, so "unknown key" points at the key and "expected a number"
points at the value.
"""

from __future__ import annotations

import copy
import re
from dataclasses import dataclass, field
from typing import Any

import yaml

from .errors import Path, Problem, ScenarioError

Mark = tuple[str, int, int]  # file, line (1-based), column (1-based)
DOTTED_KEYS = ("sweep", "quick")  # top-level mappings keyed by dotted param paths


class SafeLoader(yaml.SafeLoader):
    """PyYAML's safe loader, reading ``1e-6`` as a number as YAML 1.2 does (YAML 1.1 wants ``1.0e-6``:
    a learning rate written the way everyone writes it would otherwise arrive as a string)."""


SafeLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float", re.compile(r"^[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"), list("-+0123456789"))


def parse_value(text: str) -> Any:
    """One YAML value, read as the scenario loader reads it (``--set`` values, rule files)."""
    return yaml.load(text, Loader=SafeLoader)


@dataclass
class Document:
    """Plain data from a YAML file with the source position of every node."""

    file: str
    data: Any
    values: dict[Path, Mark] = field(default_factory=dict)
    keys: dict[Path, Mark] = field(default_factory=dict)

    def where(self, path: Path, key: bool = False) -> Mark:
        """Position of ``path`` (its key when ``key``), else of its nearest ancestor."""
        path = tuple(path)
        while True:
            table = (self.keys, self.values) if key else (self.values, self.keys)
            for marks in table:
                if path in marks:
                    return marks[path]
            if not path:
                return (self.file, 1, 1)
            path = path[:-1]

    def problem(self, path: Path, message: str, key: bool = False) -> Problem:
        from .errors import dotted

        file, line, col = self.where(path, key=key)
        return Problem(file, line, col, dotted(path), message)

    def copy(self) -> Document:
        return Document(self.file, copy.deepcopy(self.data), dict(self.values), dict(self.keys))


def _mark(file: str, node: yaml.Node) -> Mark:
    return (file, node.start_mark.line + 1, node.start_mark.column + 1)


def load_text(text: str, file: str = "<string>") -> Document:
    """Parse YAML text into a :class:`Document`; syntax errors become a :class:`ScenarioError`."""
    loader = SafeLoader(text)
    try:
        root = loader.get_single_node()
        doc = Document(file, None)
        problems: list[Problem] = []
        doc.data = _build(loader, root, (), doc, problems) if root is not None else {}
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, col = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        what = exc.problem or "invalid YAML"
        if exc.context:
            what = f"{what} ({exc.context}"
            if exc.context_mark is not None:
                what += f" at line {exc.context_mark.line + 1}, column {exc.context_mark.column + 1}"
            what += ")"
        raise ScenarioError([Problem(file, line, col, "yaml", what)]) from None
    except yaml.YAMLError as exc:  # pragma: no cover - unmarked errors are rare
        raise ScenarioError([Problem(file, 1, 1, "yaml", str(exc))]) from None
    finally:
        loader.dispose()
    if problems:
        raise ScenarioError(problems)
    return doc


def read_file(path: str) -> str:
    """A scenario (or rule) file's text; a file that cannot be read is a located error too."""
    try:
        with open(path, encoding="utf-8") as fh:
            return fh.read()
    except OSError as exc:
        raise ScenarioError([Problem(str(path), 1, 1, "file", f"cannot read: {exc.strerror}")]) from None


def load_file(path: str) -> Document:
    """Read and parse a scenario file."""
    return load_text(read_file(path), str(path))


def _build(loader: yaml.SafeLoader, node: yaml.Node, path: Path, doc: Document, problems: list) -> Any:
    doc.values[path] = _mark(doc.file, node)
    if isinstance(node, yaml.MappingNode):
        merged = getattr(node, "animat_merged", None)
        if merged is None:  # an alias revisits the same node, already flattened: count it once
            explicit = sum(1 for k, _ in node.value if k.tag != "tag:yaml.org,2002:merge")
            loader.flatten_mapping(node)  # YAML merge keys (<<) come first, explicit keys after
            merged = node.animat_merged = len(node.value) - explicit
        out: dict = {}
        from_merge: set = set()
        for i, (key_node, value_node) in enumerate(node.value):
            key = loader.construct_object(key_node, deep=True)
            if not isinstance(key, (str, int, float, bool)):
                problems.append(Problem(doc.file, *_mark(doc.file, key_node)[1:], "yaml",
                                        "mapping keys must be plain scalars"))
                continue
            key = str(key) if not isinstance(key, str) else key
            sub = path + (key,)
            if i < merged:
                if key in out:
                    continue  # the first merged mapping wins among merges
                from_merge.add(key)
            elif key in from_merge:
                from_merge.discard(key)  # an explicit key overrides a merged one
            elif key in out:
                problems.append(Problem(doc.file, *_mark(doc.file, key_node)[1:], _dot(sub),
                                        f"duplicate key '{key}'"))
                continue
            doc.keys[sub] = _mark(doc.file, key_node)
            out[key] = _build(loader, value_node, sub, doc, problems)
        return out
    if isinstance(node, yaml.SequenceNode):
        return [_build(loader, item, path + (i,), doc, problems) for i, item in enumerate(node.value)]
    return loader.construct_object(node, deep=True)


def _dot(path: Path) -> str:
    from .errors import dotted

    return dotted(path)


def apply_overrides(doc: Document, overrides: list[str]) -> Document:
    """Return a copy of ``doc`` with ``a.b.c=value`` overrides applied (values parsed as YAML).

    The overridden nodes are marked ``--set:<n>:<col>`` so that validation errors
    name the override that caused them.
    """
    doc = doc.copy()
    problems = []
    for n, text in enumerate(overrides, start=1):
        if "=" not in text:
            problems.append(Problem("--set", n, 1, text, "expected path.to.key=value"))
            continue
        key, raw = text.split("=", 1)
        parts: list = [int(p) if p.isdigit() else p for p in key.strip().split(".")]
        if parts[0] in DOTTED_KEYS and len(parts) > 2:  # their keys are themselves dotted paths
            parts = [parts[0], ".".join(str(p) for p in parts[1:])]
        if not all(str(p) for p in parts):
            problems.append(Problem("--set", n, 1, key, "empty key in path"))
            continue
        try:
            value = parse_value(raw) if raw.strip() else ""
        except yaml.YAMLError:
            value = raw
        node = doc.data
        ok = True
        for i, part in enumerate(parts[:-1]):
            if isinstance(node, dict):
                node = node.setdefault(part, {})
            elif isinstance(node, list) and isinstance(part, int) and part < len(node):
                node = node[part]
            else:
                problems.append(Problem("--set", n, 1, _dot(tuple(parts[: i + 1])),
                                        "cannot set a key inside a value that is not a mapping"))
                ok = False
                break
        if not ok:
            continue
        last = parts[-1]
        if isinstance(node, list) and isinstance(last, int) and last < len(node):
            node[last] = value
        elif isinstance(node, dict):
            node[last] = value
        else:
            problems.append(Problem("--set", n, 1, key, "cannot set a key inside a value that is not a mapping"))
            continue
        full = tuple(parts)
        mark = ("--set", n, len(key) + 2)
        for marks in (doc.values, doc.keys):
            for p in [p for p in marks if p[: len(full)] == full]:
                del marks[p]
        doc.values[full] = mark
        doc.keys[full] = ("--set", n, 1)
    if problems:
        raise ScenarioError(problems)
    return doc
