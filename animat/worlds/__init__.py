"""Built-in worlds, one file each, registered by name as entry points (group ``animat.worlds``
in ``pyproject.toml``) and imported only when a scenario names them (see :mod:`animat.registry`)."""

from .base import World

__all__ = ["World"]
