"""Level files: the one schema (:mod:`.schema`), its cross-checks (:mod:`.checks`) and I/O."""

from vehicles.level.io import load_level, parse_level, save_level
from vehicles.level.schema import LevelSpec

__all__ = ["LevelSpec", "load_level", "parse_level", "save_level"]
