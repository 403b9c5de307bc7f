"""The game's screens: level select, playing a level, and a bad level's error."""
