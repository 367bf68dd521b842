"""The standard module library; importing it registers every built-in module."""

from . import actuators, arbiters, sensors  # noqa: F401, I001  (the arena, chapter 6)
from . import coders, learners  # noqa: F401
from . import wayfinding  # noqa: F401  (chapters 7–8)
