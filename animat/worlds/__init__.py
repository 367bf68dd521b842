"""Built-in worlds, one file each; importing this package registers them."""

from . import arena  # noqa: F401, I001  (pymunk; chapter 6)
from . import arms, cartpole, grid_maze, gymnasium_world, landscape, random_walk, sampler  # noqa: F401
from .base import World

__all__ = ["World"]
