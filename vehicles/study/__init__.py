"""Studies: parameter sweeps over a level, on every core or on a cluster.

``python main.py sweep LEVEL --vary PATH=V1;V2 --seeds N --out RESULTS.csv`` runs every
combination of the varied values once per seed and writes one row per run. The parts:

- :mod:`.paths`: what a ``--vary`` path names in a level, and its TOML values;
- :mod:`.plan`: every combination, validated through the level schema before any run;
- :mod:`.measures`: one run and what it measures (goal, steps, collisions, path lengths);
- :mod:`.execute`, :mod:`.pool`, :mod:`.cluster`: the runs sent to a process pool or to Dask;
- :mod:`.results`: the results CSV, rewritten atomically after every run, and ``--resume``;
- :mod:`.stats`, :mod:`.summary`, :mod:`.plot`: success rate, mean and spread over seeds, as a
  rich table and a matplotlib figure;
- :mod:`.command`: the ``sweep`` sub-command.
"""
