"""YAML loading that remembers where every node came from.

The file is read with PyYAML's safe loader (libyaml's C parser where it is
installed: a 100,000-item list parses in a fraction of a second instead of tens
of seconds), and only plain data is accepted: every tag other than the standard
scalar, mapping and sequence tags is refused (python tags above all, on scalars,
mappings and sequences alike). The result is plain Python data plus two maps
from a key path to its position: one for the value and one for the key, so
"unknown key" points at the key and "expected a number" points at the value.

Text that cannot be data is a located problem, never a traceback: bytes that
are not UTF-8, non-printable characters, a scalar its explicit tag cannot read
(``!!float abc``), an alias that contains itself, nesting deeper than
:data:`MAX_DEPTH`, more than :data:`MAX_VALUES` values once aliases are
expanded (a "billion laughs"), a list longer than :data:`MAX_LIST`.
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

MAX_DEPTH = 50  # nested mappings/lists; the shipped scenarios need 8
MAX_VALUES = 1_000_000  # values in a document after alias expansion
MAX_LIST = 100_000  # items in one list

_TAG = "tag:yaml.org,2002:"
SCALAR_TAGS = {_TAG + t for t in ("str", "int", "float", "bool", "null", "timestamp")}
COLLECTION_TAGS = {_TAG + "map", _TAG + "seq"}
_FLOAT = re.compile(r"^[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+$")


class SafeLoader(yaml.SafeLoader):
    """PyYAML's safe loader, reading ``1e-6`` as a number as YAML 1.2 does (YAML 1.1 wants ``1.0e-6``:
    a learning rate written the way everyone writes it would otherwise arrive as a string)."""


SafeLoader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT, list("-+0123456789"))

if getattr(yaml, "__with_libyaml__", False):
    class FastLoader(yaml.CSafeLoader):
        """The same loader over libyaml's C parser (same nodes, same marks)."""

    FastLoader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT, list("-+0123456789"))
else:  # pragma: no cover - PyYAML built without libyaml
    FastLoader = SafeLoader


def parse_value(text: str) -> Any:
    """One YAML value (a ``--set`` value), read as the scenario loader reads a file: plain data only.
    Text that is not YAML raises ``yaml.YAMLError``; a value that is not plain data (a tag, a bad
    scalar) a :class:`ScenarioError` whose problems are at ``<value>``."""
    root = _compose(text, FastLoader)
    if root is None:
        return None
    doc = Document("<value>", None)
    problems: list[Problem] = []
    builder = _Builder(FastLoader(""), doc, problems)
    try:
        _check_size(root, "<value>")
        value = builder.build(root, (), 0)
    except _TooMany as exc:
        problems.append(exc.problem)
    if problems:
        raise ScenarioError(problems)
    return value


@dataclass
class Document:
    """Plain data from a YAML file with the source position of every node."""

    file: str
    data: Any
    values: dict[Path, Mark] = field(default_factory=dict)
    keys: dict[Path, Mark] = field(default_factory=dict)
    created: dict[Path, list[str]] = field(default_factory=dict)  # mappings a --set made: path -> the siblings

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
        return Document(self.file, copy.deepcopy(self.data), dict(self.values), dict(self.keys), dict(self.created))


def _mark(file: str, node: yaml.Node) -> Mark:
    return (file, node.start_mark.line + 1, node.start_mark.column + 1)


def load_text(text: str, file: str = "<string>") -> Document:
    """Parse YAML text into a :class:`Document`; every problem becomes a located :class:`ScenarioError`."""
    doc = Document(file, None)
    problems: list[Problem] = []
    try:
        root = _compose(text, FastLoader)
    except yaml.YAMLError as exc:
        err = exc
        if FastLoader is not SafeLoader and len(text) < 200_000:
            try:  # PyYAML's own messages say more ("but got ':'") than libyaml's; errors are rare
                _compose(text, SafeLoader)
            except yaml.YAMLError as slow:
                err = slow
            except RecursionError:
                pass
        raise ScenarioError([_yaml_problem(err, text, file)]) from None
    except RecursionError:  # the pure-Python composer on deep nesting
        raise ScenarioError([_too_deep(text, file)]) from None
    builder = _Builder(FastLoader(""), doc, problems)
    try:
        if root is not None and "*" in text:  # only aliases can make a document larger than its text
            _check_size(root, file)
        doc.data = builder.build(root, (), 0) if root is not None else {}
    except _TooMany as exc:
        problems.append(exc.problem)
    finally:
        builder.loader.dispose()
    if problems:
        raise ScenarioError(problems)
    return doc


def _compose(text: str, cls: type) -> yaml.Node | None:
    loader = cls(text)
    try:
        return loader.get_single_node()
    finally:
        loader.dispose()


def _yaml_problem(exc: yaml.YAMLError, text: str, file: str) -> Problem:
    if isinstance(exc, yaml.reader.ReaderError):
        line, col = _position(text, exc.position, exc)
        char = exc.character
        code = f"#x{ord(char):04x}" if isinstance(char, str) else f"#x{char:02x}"
        return Problem(file, line, col, "yaml", f"non-printable character {code} is not allowed in YAML "
                       "(inside double quotes, write it as an escape such as \\x07)")
    if isinstance(exc, yaml.MarkedYAMLError):
        mark = exc.problem_mark or exc.context_mark
        line, col = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        what = exc.problem or "invalid YAML"
        if exc.context:
            what = f"{what} ({exc.context}"
            if exc.context_mark is not None:
                what += f" at line {exc.context_mark.line + 1}, column {exc.context_mark.column + 1}"
            what += ")"
        return Problem(file, line, col, "yaml", what)
    return Problem(file, 1, 1, "yaml", str(exc))  # pragma: no cover - unmarked errors are rare


def _position(text: str, position: int, exc: yaml.reader.ReaderError) -> tuple[int, int]:
    """(line, column) of a reader error; libyaml counts bytes of the UTF-8 text, PyYAML characters."""
    if exc.encoding is not None or FastLoader is not SafeLoader:
        head = text.encode("utf-8")[:position].decode("utf-8", errors="ignore")
        if len(head) > len(text) or not text.startswith(head):
            head = text[:position]
    else:
        head = text[:position]
    return head.count("\n") + 1, len(head) - (head.rfind("\n") + 1) + 1


def _too_deep(text: str, file: str) -> Problem:
    """Where nesting first goes deeper than MAX_DEPTH (the events are read iteratively)."""
    depth, loader = 0, SafeLoader(text)
    try:
        while loader.check_event():
            ev = loader.get_event()
            if isinstance(ev, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
                depth += 1
                if depth > MAX_DEPTH + 1:  # the root is depth 0 to the builder
                    m = ev.start_mark
                    return Problem(file, m.line + 1, m.column + 1, "yaml", f"nested deeper than {MAX_DEPTH} levels")
            elif isinstance(ev, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
                depth -= 1
    except yaml.YAMLError as exc:
        return _yaml_problem(exc, text, file)
    finally:
        loader.dispose()
    return Problem(file, 1, 1, "yaml", f"nested deeper than {MAX_DEPTH} levels")  # pragma: no cover


def _check_size(root: yaml.Node, file: str) -> None:
    """Refuse a document of more than MAX_VALUES values once aliases are expanded, before expanding
    them: sizes are counted once per distinct node (a loop counts as one value, reported later)."""
    sizes: dict[int, int] = {}
    visiting: set[int] = set()
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    while stack:  # iterative post-order: no recursion however deep
        node, done = stack.pop()
        key = id(node)
        if done:
            visiting.discard(key)
            sizes[key] = min(1 + sum(sizes.get(id(c), 1) for c in _children(node)), MAX_VALUES + 1)
        elif key not in sizes and key not in visiting:
            visiting.add(key)
            stack.append((node, True))
            stack.extend((c, False) for c in _children(node))
    if sizes[id(root)] <= MAX_VALUES:
        return
    node = root
    while not isinstance(node, yaml.ScalarNode):  # down to where the expansion happens
        big = [c for c in _children(node) if sizes.get(id(c), 1) > MAX_VALUES]
        if len(big) != 1:
            break
        node = big[0]
    raise _TooMany(Problem(file, *_mark(file, node)[1:], "yaml", f"more than {MAX_VALUES:,} values once aliases "
                           "are expanded (the limit): an alias that repeats a large anchor many times?"))


def _children(node: yaml.Node) -> list:
    if isinstance(node, yaml.ScalarNode):
        return []
    if isinstance(node, yaml.MappingNode):
        return [c for kv in node.value for c in kv]
    return list(node.value)


class _TooMany(Exception):
    def __init__(self, problem: Problem):
        self.problem = problem


def read_file(path: str) -> str:
    """A scenario (or rule) file's text; a file that cannot be read, or is not UTF-8, is a located error too."""
    try:
        with open(path, "rb") as fh:
            data = fh.read()
    except OSError as exc:
        raise ScenarioError([Problem(str(path), 1, 1, "file", f"cannot read: {exc.strerror}")]) from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        head = data[:exc.start].decode("utf-8", errors="replace")
        line, col = head.count("\n") + 1, len(head) - (head.rfind("\n") + 1) + 1
        raise ScenarioError([Problem(str(path), line, col, "file", f"not UTF-8 text: byte 0x{data[exc.start]:02x} "
                                     "cannot start or continue a character (save the file as UTF-8)")]) from None


def load_file(path: str) -> Document:
    """Read and parse a scenario file."""
    return load_text(read_file(path), str(path))


class _Builder:
    """Nodes to plain data with marks, refusing what is not plain data (see the module docstring)."""

    def __init__(self, loader, doc: Document, problems: list):
        self.loader, self.doc, self.problems = loader, doc, problems
        self.values = 0
        self.open: set[int] = set()  # the nodes being built: an alias back to one is a loop

    def problem(self, node: yaml.Node, path: Path, message: str) -> None:
        self.problems.append(Problem(self.doc.file, *_mark(self.doc.file, node)[1:], _dot(path) if path else "yaml",
                                     message))

    def build(self, node: yaml.Node, path: Path, depth: int) -> Any:
        doc = self.doc
        self.values += 1
        if self.values > MAX_VALUES:
            raise _TooMany(Problem(doc.file, *_mark(doc.file, node)[1:], "yaml", f"more than {MAX_VALUES:,} values "
                                   "once aliases are expanded (the limit; an alias that repeats a large anchor "
                                   "many times?)"))
        if depth > MAX_DEPTH:
            raise _TooMany(Problem(doc.file, *_mark(doc.file, node)[1:], "yaml",
                                   f"nested deeper than {MAX_DEPTH} levels"))
        doc.values[path] = _mark(doc.file, node)
        if isinstance(node, yaml.ScalarNode):
            return self.scalar(node, path)
        if node.tag not in COLLECTION_TAGS:
            self.problem(node, path, f"the tag {_short(node.tag)} is not allowed: a scenario holds plain data "
                         "(mappings, lists, strings, numbers, booleans, null)")
            return None
        if id(node) in self.open:
            self.problem(node, path, "an alias refers to the anchor that contains it (a loop)")
            return None
        self.open.add(id(node))
        try:
            if isinstance(node, yaml.MappingNode):
                return self.mapping(node, path, depth)
            if len(node.value) > MAX_LIST:
                self.problem(node, path, f"a list of {len(node.value):,} items; the limit is {MAX_LIST:,}")
                return None
            return [self.build(item, path + (i,), depth + 1) for i, item in enumerate(node.value)]
        finally:
            self.open.discard(id(node))

    def scalar(self, node: yaml.ScalarNode, path: Path) -> Any:
        if node.tag not in SCALAR_TAGS:
            self.problem(node, path, f"the tag {_short(node.tag)} is not allowed: a scenario holds plain data "
                         "(strings, numbers, booleans, null)")
            return None
        try:
            return self.loader.yaml_constructors[node.tag](self.loader, node)
        except (yaml.YAMLError, ValueError, KeyError, TypeError, OverflowError, AttributeError):
            self.problem(node, path, f"{node.value!r} cannot be read as {_short(node.tag)}")
            return None

    def mapping(self, node: yaml.MappingNode, path: Path, depth: int) -> dict:
        doc, loader = self.doc, self.loader
        merged = getattr(node, "animat_merged", None)
        if merged is None:  # an alias revisits the same node, already flattened: count it once
            explicit = sum(1 for k, _ in node.value if k.tag != "tag:yaml.org,2002:merge")
            try:
                loader.flatten_mapping(node)  # YAML merge keys (<<) come first, explicit keys after
            except yaml.YAMLError as exc:
                self.problem(node, path, exc.problem or str(exc))
                return {}
            merged = node.animat_merged = len(node.value) - explicit
        out: dict = {}
        from_merge: set = set()
        for i, (key_node, value_node) in enumerate(node.value):
            if not isinstance(key_node, yaml.ScalarNode):
                self.problem(key_node, path, "mapping keys must be plain scalars")
                continue
            key = self.scalar(key_node, path)
            if not isinstance(key, (str, int, float, bool)):
                if key is not None or key_node.tag in SCALAR_TAGS:
                    self.problem(key_node, path, "mapping keys must be plain scalars")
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
                self.problem(key_node, sub, f"duplicate key '{key}'")
                continue
            doc.keys[sub] = _mark(doc.file, key_node)
            out[key] = self.build(value_node, sub, depth + 1)
        return out


def _short(tag: str) -> str:
    return "!!" + tag[len(_TAG):] if tag.startswith(_TAG) else tag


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
            value = raw  # not YAML: the text itself (a string with a colon, say)
        except ScenarioError as exc:
            problems.append(Problem("--set", n, len(key) + 2, key, exc.problems[0].message))
            continue
        node = doc.data
        ok = True
        created = []  # mappings the override makes: their marks are the --set's too
        for i, part in enumerate(parts[:-1]):
            if isinstance(node, dict):
                if part not in node:
                    created.append(tuple(parts[: i + 1]))
                    if isinstance(part, str) and created[-1] not in doc.created:
                        doc.created[created[-1]] = [str(k) for k in node]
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
        for p in [*created, full]:
            doc.values[p] = mark
            doc.keys[p] = ("--set", n, 1)
    if problems:
        raise ScenarioError(problems)
    return doc
