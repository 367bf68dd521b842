"""Way-finding (thesis chapters 1, 7 and 8): landmark sensing, dead reckoning, and way-finders that locate
goal places out of sight. Each module is an entry point (``animat.modules`` in ``pyproject.toml``),
imported only when a scenario names it."""
