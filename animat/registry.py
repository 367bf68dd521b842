"""Type names to classes: the registry of worlds, modules, figure kinds and ``use:`` template folders.

Built-ins are registered the way plug-ins are: as entry points in ``pyproject.toml``::

    [project.entry-points."animat.modules"]
    onehot = "animat.behaviours.coders.onehot:OneHot"

    [project.entry-points."animat.worlds"]
    random_walk = "animat.worlds.random_walk:RandomWalk"

    [project.entry-points."animat.figures"]
    learning_curve = "animat.plots.curves:LearningCurve"

    [project.entry-points."animat.templates"]
    animat = "animat.behaviours.templates"      # a package whose folder holds <name>.yaml

Nothing is imported until its type name is asked for, so validating a random-walk
scenario imports neither pymunk nor the arena. Names come from three places:

* entry points of the groups above (any installed distribution; read once, lazily);
* classes decorated in this process with :func:`animat.module.module` or
  :func:`animat.module.world` (a class defined in a test or a notebook);
* ``package.module:Class`` in a scenario, when ``package`` is listed under ``plugins:``.

One name given to two different classes is an error, for worlds as for modules. An
entry point that cannot be loaded is skipped with a warning when every type is listed
(``animat modules``, ``animat schema``); naming it in a scenario is an error that says why.
"""

from __future__ import annotations

import importlib
import importlib.machinery
import importlib.util
import re
import sys
import warnings
from collections.abc import Iterator, Mapping
from importlib import metadata
from pathlib import Path

from .figure import Figure
from .module import DECLARED, Module
from .worlds.base import World

GROUPS = {"module": "animat.modules", "world": "animat.worlds", "figure": "animat.figures"}
TEMPLATE_GROUP = "animat.templates"
BASES: dict[str, type] = {"module": Module, "world": World, "figure": Figure}

IDENT = r"[A-Za-z_][A-Za-z0-9_]*"
PLUGIN_TYPE = re.compile(rf"^(?P<module>{IDENT}(?:\.{IDENT})*):(?P<cls>{IDENT})$")


class RegistryError(KeyError):
    """A type name that cannot be resolved; ``args[0]`` is the readable message."""

    def __str__(self) -> str:
        return str(self.args[0])


def _entry_points(group: str) -> dict[str, list[metadata.EntryPoint]]:
    """Entry points of ``group`` by name; a name given twice (to different objects) keeps both."""
    found: dict[str, list[metadata.EntryPoint]] = {}
    for ep in metadata.entry_points(group=group):
        same = found.setdefault(ep.name, [])
        if all(e.value != ep.value for e in same):
            same.append(ep)
    return found


class Registry(Mapping):
    """The types of one kind (``module`` or ``world``) by name, loaded on first use.

    Iterating gives the names without importing anything; ``registry[name]`` imports the
    class (raising :class:`RegistryError` with a readable message); :meth:`available`
    loads every type, skipping broken entry points with a warning."""

    def __init__(self, kind: str):
        self.kind = kind
        self.group = GROUPS[kind]
        self._points: dict[str, list[metadata.EntryPoint]] | None = None
        self._loaded: dict[str, type] = {}

    def points(self) -> dict[str, list[metadata.EntryPoint]]:
        if self._points is None:
            self._points = _entry_points(self.group)
        return self._points

    def refresh(self) -> None:
        """Forget what was discovered and loaded (after installing a distribution in-process)."""
        self._points = None
        self._loaded = {}

    def names(self) -> list[str]:
        return sorted(set(self.points()) | set(DECLARED.setdefault(self.kind, {})))

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())

    def __len__(self) -> int:
        return len(self.names())

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and (name in self.points() or name in DECLARED.setdefault(self.kind, {}))

    def __getitem__(self, name: str) -> type:
        if name in self._loaded:
            return self._loaded[name]
        eps = self.points().get(name, [])
        if len(eps) > 1:
            raise RegistryError(f"{self.kind} type '{name}' is registered twice: by entry points "
                                f"{' and '.join(repr(e.value) for e in eps)} ({self.group})")
        declared = DECLARED.setdefault(self.kind, {}).get(name)
        if not eps:
            if declared is None:
                raise RegistryError(f"unknown {self.kind} type '{name}'")
            self._loaded[name] = declared
            return declared
        ep = eps[0]
        try:
            obj = ep.load()
        except Exception as exc:  # a broken plug-in: say which and why, never a traceback
            raise RegistryError(f"{self.kind} type '{name}' cannot be loaded from entry point {ep.value!r}: "
                                f"{type(exc).__name__}: {exc}") from None
        base = BASES[self.kind]
        if not (isinstance(obj, type) and issubclass(obj, base)):
            raise RegistryError(f"entry point {name} = {ep.value!r} ({self.group}) is not a {base.__name__} subclass")
        declared = DECLARED.setdefault(self.kind, {}).get(name)  # loading may have run the class's decorator
        if declared is not None and declared is not obj:
            raise RegistryError(f"{self.kind} type '{name}' is registered twice: by entry point {ep.value!r} and "
                                f"by {declared.__module__}:{declared.__qualname__}")
        own = obj.__dict__.get("type_name", "")
        if own and own != name:
            raise RegistryError(f"entry point {name} = {ep.value!r} names a class registered as '{own}'")
        obj.type_name = name
        self._loaded[name] = obj
        return obj

    def available(self) -> dict[str, type]:
        """Every type that loads, by name; a broken one is skipped with a warning."""
        out = {}
        for name in self.names():
            try:
                out[name] = self[name]
            except RegistryError as exc:
                warnings.warn(f"animat: skipping {exc}", stacklevel=2)
        return out


MODULES = Registry("module")
WORLDS = Registry("world")
FIGURES = Registry("figure")  # figure kinds (animat/figure.py), by the name a figures: entry gives as kind:
TABLES = {"module": MODULES, "world": WORLDS, "figure": FIGURES}


def find_plugin(package: str, base: str | Path | None = None) -> importlib.machinery.ModuleSpec | None:
    """Where the listed plug-in ``package`` would be imported from: the Python path, else the folder
    ``base`` (the scenario's); None when it is in neither. Nothing is imported."""
    if package in sys.modules:
        return getattr(sys.modules[package], "__spec__", None) or importlib.machinery.ModuleSpec(package, None)
    try:
        spec = importlib.util.find_spec(package)
    except (ImportError, ValueError):
        spec = None
    if spec is None and base is not None:
        spec = importlib.machinery.PathFinder.find_spec(package, [str(base)])
    return spec


def _import_plugin(package: str, base: str | Path | None) -> None:
    """Import the listed plug-in ``package`` from the Python path or, failing that, from ``base``: only
    that package is made importable (the folder is not put on ``sys.path``)."""
    if package in sys.modules or base is None:
        return
    try:
        if importlib.util.find_spec(package) is not None:
            return
    except (ImportError, ValueError):
        return
    spec = importlib.machinery.PathFinder.find_spec(package, [str(base)])
    if spec is None or spec.loader is None:
        return
    mod = importlib.util.module_from_spec(spec)
    sys.modules[package] = mod
    try:
        spec.loader.exec_module(mod)
    except BaseException:
        del sys.modules[package]
        raise


def _plugin_import_error(name: str, module: str, cls: str, exc: BaseException) -> str:
    """What went wrong importing ``module:cls``, naming the file and the nearest names where it can."""
    from .errors import suggest

    if isinstance(exc, ModuleNotFoundError) and exc.name and module.startswith(exc.name) and "." in exc.name:
        parent_name, _, missing = exc.name.rpartition(".")
        parent = sys.modules.get(parent_name)
        folder = list(getattr(parent, "__path__", []) or [])
        near = [p.stem for f in folder for p in Path(f).glob("*.py") if p.stem != "__init__"]
        near += [p.name for f in folder for p in Path(f).iterdir() if (p / "__init__.py").is_file()]
        where = f" ({folder[0]})" if folder else ""
        hint = suggest(missing, near)
        return f"cannot import '{name}': package '{parent_name}'{where} has no module '{missing}'{hint}"
    if isinstance(exc, _NoClass):
        mod = sys.modules.get(module)
        file = getattr(mod, "__file__", None) or module
        classes = sorted(k for k, v in vars(mod).items() if isinstance(v, type) and not k.startswith("_")) \
            if mod is not None else []
        hint = suggest(cls, classes)
        listing = f" (classes there: {', '.join(classes)})" if classes and not hint else ""
        return f"cannot import '{name}': {file} defines no '{cls}'{hint}{listing}"
    return f"cannot import '{name}': {type(exc).__name__}: {exc}"


class _NoClass(Exception):
    """The plug-in's module imported but has no attribute of the class's name."""


def resolve(kind: str, name: str, plugins: list[str], base: str | Path | None = None) -> type:
    """The module or world class named ``name`` in a scenario: a registered type name, or
    ``package.module:Class`` where ``package`` is listed under ``plugins:`` (imported from the
    Python path, or else from ``base``, the scenario's folder). Raises :class:`RegistryError` (a
    ``KeyError``) with a readable message."""
    from .errors import suggest

    table = TABLES[kind]
    if ":" in name:
        m = PLUGIN_TYPE.match(name)
        if m is None:
            raise RegistryError(f"'{name}' is neither a registered {kind} type nor package.module:Class "
                                "(dotted identifiers, then one class name)")
        package = m["module"].split(".")[0]
        if package not in plugins:
            listed = next((p for p in plugins if suggest(package, [p])), None)
            typo = f" (plugins: lists '{listed}': a typo?)" if listed else ""
            raise RegistryError(f"'{name}' is from package '{package}', which is not listed under plugins:{typo}")
        try:
            _import_plugin(package, base)
            mod = importlib.import_module(m["module"])
            if not hasattr(mod, m["cls"]):
                raise _NoClass(m["cls"])
            obj = getattr(mod, m["cls"])
        except Exception as exc:  # ImportError, a missing class, or whatever the plug-in raises on import
            raise RegistryError(_plugin_import_error(name, m["module"], m["cls"], exc)) from None
        base_cls = BASES[kind]
        if not (isinstance(obj, type) and issubclass(obj, base_cls)):
            raise RegistryError(f"'{name}' is not a {base_cls.__name__} subclass")
        return obj
    if name not in table:
        names = table.names()
        hint = suggest(name, names)
        known = "" if hint else f" (known: {', '.join(names)})"
        raise RegistryError(f"unknown {kind} type '{name}'{hint}{known}")
    return table[name]


# ----------------------------------------------------------------------------- use: templates


def template_folders() -> dict[str, Path]:
    """Folders of shipped ``use:`` templates: entry point name -> folder (broken ones warned and skipped)."""
    out = {}
    for name, eps in sorted(_entry_points(TEMPLATE_GROUP).items()):
        for ep in eps:
            try:
                obj = ep.load()
                folder = Path(obj.__file__).resolve().parent
            except Exception as exc:  # a broken plug-in must not take the built-in templates down with it
                warnings.warn(f"animat: skipping template entry point {name!r} ({ep.value}): {exc}", stacklevel=2)
                continue
            out[name if len(eps) == 1 else f"{name} ({ep.value})"] = folder
    return out


def templates() -> dict[str, list[Path]]:
    """Every shipped template by name (a name in two folders lists both: using it is an error)."""
    out: dict[str, list[Path]] = {}
    for folder in template_folders().values():
        for path in sorted(folder.glob("*.yaml")):
            out.setdefault(path.stem, []).append(path)
    return out


__all__ = ["FIGURES", "MODULES", "WORLDS", "Registry", "RegistryError", "find_plugin", "resolve", "template_folders",
           "templates"]
