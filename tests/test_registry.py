"""The registry (animat/registry.py): built-ins as entry points, loaded lazily by type name."""

import importlib
import inspect
import pkgutil
import subprocess
import sys
import textwrap
from importlib import metadata
from pathlib import Path

import pytest

import animat.behaviours
import animat.worlds
from animat import registry
from animat.module import DECLARED, Module, module, world
from animat.worlds.base import World

ROOT = Path(__file__).resolve().parents[1]


def _builtin_classes() -> list[tuple[str, str, type]]:
    """(kind, name, class) of every class decorated in animat.behaviours and animat.worlds."""
    found = []
    for pkg in (animat.behaviours, animat.worlds):
        for info in pkgutil.walk_packages(pkg.__path__, pkg.__name__ + "."):
            mod = importlib.import_module(info.name)
            for _, cls in inspect.getmembers(mod, inspect.isclass):
                if cls.__module__ == mod.__name__ and cls.__dict__.get("type_name"):
                    kind = "module" if issubclass(cls, Module) else "world"
                    found.append((kind, cls.__dict__["type_name"], cls))
    return found


def test_every_decorated_builtin_is_reachable_by_its_entry_point():
    classes = _builtin_classes()
    assert len(classes) >= 30
    for kind, name, cls in classes:
        group = registry.GROUPS[kind]
        assert name in registry.TABLES[kind].points(), (
            f"{cls.__module__}:{cls.__qualname__} is decorated @{kind}({name!r}) but has no entry point: add "
            f'{name} = "{cls.__module__}:{cls.__qualname__}" under [project.entry-points."{group}"] in '
            "pyproject.toml, then run make (entry points are read from the installed metadata)")
        assert registry.TABLES[kind][name] is cls


def test_every_builtin_entry_point_loads_its_own_class():
    for kind, table in registry.TABLES.items():
        for name in table.names():
            cls = table[name]
            assert issubclass(cls, registry.BASES[kind]) and cls.type_name == name


def _run(code: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code), *args], capture_output=True, text=True,
                          cwd=ROOT, timeout=120)


def test_validating_a_random_walk_imports_neither_pymunk_nor_the_arena():
    proc = _run("""
        import sys
        from animat.cli.main import app
        try:
            app(["validate", "scenarios/ch2_random_walk_single.yaml"])
        except SystemExit as exc:
            assert exc.code == 0, exc.code
        heavy = sorted(m for m in sys.modules if m.split(".")[0] == "pymunk" or m.startswith("animat.worlds.arena")
                       or m in ("animat.behaviours.sensors", "animat.worlds.cartpole", "matplotlib"))
        print("imported:", heavy)
    """)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[-1] == "imported: []"


def test_a_world_name_given_twice_is_an_error():
    class One(World):
        def reset(self, mask): ...
        def step(self, mask): ...

    class Two(World):
        def reset(self, mask): ...
        def step(self, mask): ...

    world("test_dup_world")(One)
    try:
        with pytest.raises(ValueError, match="world type 'test_dup_world' is registered twice: "
                           r"test_registry:.*One and test_registry:.*Two"):
            world("test_dup_world")(Two)
        assert registry.WORLDS["test_dup_world"] is One  # a class defined in a test is registered in-process
    finally:
        del DECLARED["world"]["test_dup_world"]
        registry.WORLDS.refresh()


def test_a_decorated_class_may_not_take_a_builtin_name():
    class Fake(Module):
        pass

    from animat.behaviours.coders.onehot import OneHot

    del DECLARED["module"]["onehot"]  # as in a process that has not loaded the built-in yet
    module("onehot")(Fake)
    try:
        registry.MODULES.refresh()
        with pytest.raises(registry.RegistryError, match="module type 'onehot' is registered twice: by entry point "
                           "'animat.behaviours.coders.onehot:OneHot' and by test_registry:"):
            registry.MODULES["onehot"]
    finally:
        DECLARED["module"]["onehot"] = OneHot
        registry.MODULES.refresh()


def _fake_points(monkeypatch, group: str, eps: list[metadata.EntryPoint]) -> registry.Registry:
    real = metadata.entry_points
    monkeypatch.setattr(metadata, "entry_points",
                        lambda group=None, _g=group: [*real(group=group), *eps] if group == _g else real(group=group))
    return registry.Registry("world" if group == "animat.worlds" else "module")


def test_two_entry_points_with_one_name_are_an_error(monkeypatch):
    ep = metadata.EntryPoint(name="random_walk", value="animat.worlds.grid_maze:GridMaze", group="animat.worlds")
    table = _fake_points(monkeypatch, "animat.worlds", [ep])
    with pytest.raises(registry.RegistryError) as info:
        table["random_walk"]
    assert str(info.value) == ("world type 'random_walk' is registered twice: by entry points "
                               "'animat.worlds.random_walk:RandomWalk' and 'animat.worlds.grid_maze:GridMaze' "
                               "(animat.worlds)")
    assert table["grid_maze"].__name__ == "GridMaze"  # the other names are not affected


def test_a_broken_entry_point_is_skipped_with_a_warning_and_an_error_when_named(monkeypatch):
    ep = metadata.EntryPoint(name="broken", value="animat_no_such_package.mod:Thing", group="animat.modules")
    table = _fake_points(monkeypatch, "animat.modules", [ep])
    with pytest.warns(UserWarning, match="animat: skipping module type 'broken' cannot be loaded from entry point "
                      "'animat_no_such_package.mod:Thing': ModuleNotFoundError"):
        loaded = table.available()
    assert "broken" not in loaded and "onehot" in loaded
    with pytest.raises(registry.RegistryError, match="cannot be loaded from entry point"):
        table["broken"]


def test_the_shipped_templates_come_from_their_entry_point():
    shipped = registry.templates()
    assert shipped["local_navigation"] == [ROOT / "behaviours" / "templates" / "local_navigation.yaml"]


PLUGIN_SCENARIO = """\
name: plug
world: {{type: random_walk}}
plugins: {plugins}
agent:
  modules:
    code: {{type: "{type}", inputs: {{index: world.state}}, size: 5}}
"""


@pytest.mark.parametrize("plugins,type_,message", [
    ("['']", "onehot", "s.yaml:3:11: plugins[0]: expected a top-level package name (an identifier such as "
     "my_animat_modules) (got '')"),
    ("[os]", "..os:system", "s.yaml:6:18: agent.modules.code.type: '..os:system' is neither a registered module "
     "type nor package.module:Class (dotted identifiers, then one class name)"),
    ("[]", ":OneHot", "s.yaml:6:18: agent.modules.code.type: ':OneHot' is neither a registered module type nor "
     "package.module:Class (dotted identifiers, then one class name)"),
    ("[os]", "os:system", "s.yaml:6:18: agent.modules.code.type: 'os:system' is not a Module subclass"),
])
def test_bad_plugin_names_are_exit_2_with_a_located_message(tmp_path, plugins, type_, message):
    path = tmp_path / "s.yaml"
    path.write_text(PLUGIN_SCENARIO.format(plugins=plugins, type=type_))
    proc = subprocess.run([sys.executable, "-m", "animat.cli.main", "validate", str(path)], capture_output=True,
                          text=True, cwd=tmp_path, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    assert proc.stderr.splitlines()[0] == message.replace("s.yaml", str(path))


def test_every_figure_kind_is_a_figure_model_named_by_its_entry_point():
    from typing import get_args

    from animat.figure import Figure

    kinds = registry.FIGURES.available()
    assert len(kinds) >= 10
    for name, cls in kinds.items():
        assert issubclass(cls, Figure) and get_args(cls.model_fields["kind"].annotation) == (name,)
        assert cls.source in ("table", "summary", "probes", "run_dir")


def test_an_unknown_figure_kind_is_a_located_error():
    from animat.dsl import ScenarioError, load_scenario_text

    text = PLUGIN_SCENARIO.format(plugins="[]", type="onehot") + "figures: [{kind: learning_curv, metric: trials}]\n"
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(text, "s.yaml")
    kinds = ", ".join(registry.FIGURES.names())
    assert str(info.value) == (f"s.yaml:7:18: figures[0].kind: unknown figure kind 'learning_curv'; did you mean "
                               f"'learning_curve'? (kinds: {kinds})")
