"""The import contracts of pyproject.toml cover the whole engine (tools/lint_imports.py checks them)."""

from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10: import-linter brings tomli
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[1]


def _contracts() -> dict[str, dict]:
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    return {c["name"]: c for c in config["tool"]["importlinter"]["contracts"]}


def test_the_engine_contract_names_every_engine_module():
    engine = {f"animat.{p.stem}" for p in (ROOT / "animat").glob("*.py") if p.stem != "__init__"}
    engine |= {f"animat.{p.parent.name}" for p in (ROOT / "animat").glob("*/__init__.py")}
    listed = set(_contracts()["the engine never imports the module library or the CLI"]["source_modules"])
    assert engine - listed == set(), ("a new engine module must be listed in the first import contract of "
                                      "pyproject.toml (and in the list of what behaviours may not import, "
                                      "unless it is part of the public surface)")
    assert listed - engine == set()


def test_modules_may_import_only_the_public_surface():
    contract = _contracts()["modules import only the engine's public surface"]
    engine = set(_contracts()["the engine never imports the module library or the CLI"]["source_modules"])
    public = engine - set(contract["forbidden_modules"])
    assert public == {"animat.module", "animat.errors", "animat.dsl", "animat.seeds", "animat.rundir"}
