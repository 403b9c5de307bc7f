"""The audit's defaults, importable without the simulation (the command line's parser)."""

DEFAULT_TRIES = 1000  # networks an audit tries unless told
DEFAULT_SEED = 0  # the search's seed unless told
