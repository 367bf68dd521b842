"""Way-finding (thesis chapters 1, 7 and 8): landmark sensing, dead reckoning, and way-finders that locate
goal places out of sight. Importing this package registers the modules."""

from . import homing, landmark_frames, scoring, sensors, topological_map  # noqa: F401
