"""Check the import contracts of pyproject.toml ([tool.importlinter]) with import-linter.

import-linter (through grimp) finds a package's modules by walking its folder, but animat's
``animat.behaviours`` and ``animat.cli`` live in ``behaviours/`` and ``cli/`` (the ``package-dir``
mapping of pyproject.toml). So the package is laid out as installed, in a temporary folder that
comes first on ``PYTHONPATH``, and ``lint-imports`` reads that copy. Exit status: lint-imports's.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10: import-linter brings tomli
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[1]


def lay_out(dest: Path) -> None:
    """Copy every mapped package of pyproject.toml to ``dest`` as the import system sees it."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    mapping = config["package-dir"]
    for package in sorted(mapping, key=lambda p: p.count(".")):  # parents first: children land inside them
        target = dest.joinpath(*package.split("."))
        shutil.copytree(ROOT / mapping[package], target, dirs_exist_ok=True,
                        ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))


def main() -> int:
    with tempfile.TemporaryDirectory(prefix="animat-imports-") as tmp:
        lay_out(Path(tmp))
        env = {**os.environ, "PYTHONPATH": os.pathsep.join([tmp, os.environ.get("PYTHONPATH", "")]).rstrip(os.pathsep)}
        exe = Path(sys.executable).parent / "lint-imports"
        cmd = [str(exe), "--config", str(ROOT / "pyproject.toml"), "--no-cache"]
        return subprocess.run(cmd, env=env, cwd=tmp).returncode


if __name__ == "__main__":
    sys.exit(main())
