"""Expert demonstrations: the container and its file format, loading from files, imitation and Minari, and recording."""

from sb3_sail.demos.demonstrations import Demonstrations, load_demos

__all__ = ["Demonstrations", "load_demos"]
