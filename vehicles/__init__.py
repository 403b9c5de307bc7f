"""Vehicles: behaviour-controlled machines after Wilhelms and Skinner's Notion system (GI '89).

The package is split by job, and only :mod:`vehicles.frontend` (a later addition) may import
pygame:

- :mod:`vehicles.network`: networks as plain data (nodes, ports, connections), the registry of
  node types and the shared, numpy-vectorised evaluator (paper 2.3 and 3).
- :mod:`vehicles.sensing`: batched sensors (paper 2.1).
- :mod:`vehicles.world`: the pymunk world, effectors, dynamics and collision response
  (paper 2.2 and 2.4), goals.
- :mod:`vehicles.level`: the versioned level file format, its validation and saving.
- :mod:`vehicles.run`: the run service every caller steps, summaries, traces and the
  command line.

Conventions used throughout: world units are abstract lengths (one unit is drawn as one pixel
at zoom 1); time is in seconds of simulated time; angles in files and public APIs are degrees,
counter-clockwise, with 0 along the world (or body) +x axis; internally angles are radians. The
body frame has +x pointing forward and +y to the vehicle's left.
"""

__version__ = "0.1.0"
