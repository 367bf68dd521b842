"""The standard module library. Each module is registered by name as an entry point (group
``animat.modules`` in ``pyproject.toml``) and imported only when a scenario names it."""
