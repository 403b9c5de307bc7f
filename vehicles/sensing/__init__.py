"""Sensors (paper 2.1), read for every vehicle at once.

This docstring is the one statement of the sensing laws (``levels/README.md`` repeats them for
level authors); :mod:`vehicles.sensing.bank` keeps the sensors and
:mod:`vehicles.sensing.kernels` computes them, in one compiled kernel for every sensor at once.

What a sensor sees: its *sector* is every point whose distance from the sensor lies within its
linear range (``range = [minimum, maximum]``, world units) and whose bearing from its axis is at
most its angular range (``angle``, the half-width in degrees either side of the axis). The
reading comes from the nearest point of each object that lies inside the sector (circles,
polygons and the border walls alike); an object wholly outside the sector is not seen. An
object straddling the minimum range is seen at the minimum range. A sensor never senses its own
body; an object the sensor lies inside is sensed at distance 0 whatever its bearing, in the
direction of its centre. Distance and proximity sensors sense solid things (obstacles, walls,
props and other vehicles); quality sensors sense every object, goal regions included, whose
qualities match their filter.

How strongly, with ``d`` the distance to that nearest point in the sector: ``scale = [at
minimum, at maximum]`` is interpolated linearly over the range to ``scale(d)``; ``falloff`` (0
to 1, proximity and quality sensors only) weakens a stimulus linearly off the axis,
``off = 1 - falloff * bearing / angle``. A quality sensor further multiplies by the object's
*match* with its filter (0 to 1, see :class:`vehicles.level.schema.QualityFilter`).

What each kind reads, as a scalar and a unit direction (body frame, toward the stimulus):

==========  ==============================================  ============================
kind        ``mode = "nearest"``                            nothing in range
==========  ==============================================  ============================
distance    ``scale(d) * d``, world units (default scale    ``maximum * scale[1]``
            [1, 1]: the raw distance)                       (the maximum by default)
proximity   ``scale(d) * off / max(d, 1)``, per world unit:  0
            the inverse of distance (default scale [1, 1]);
            its scale is >= 0 and never rises with
            distance, so the reading always falls with it
quality     ``scale(d) * off * match`` (default scale       0
            [1, 0]: 1 near, 0 at the maximum)
==========  ==============================================  ============================

With ``mode = "average"`` the reading is the mean over every object seen instead (the mean
scaled distance, or the mean stimulus), and the direction is the mean of the objects' unit
directions weighted by their stimulus: the reading of each for proximity and quality sensors,
its proximity ``1 / max(d, 1)`` for distance sensors (a nearer object pulls harder). When
nothing is in range the direction is the zero vector. Sums run over the objects in the world's
order, so a reading is the same to the last bit however the search found them.

How the neighbours are found (:mod:`vehicles.sensing.kernels` says it in full): each read, the
centres of the shapes a channel can sense are sorted into a uniform grid of square cells (one
grid of fixed shapes, one of moving shapes), about as wide as the shortest sensor range; each
sensor visits only the cells its range reaches and computes the exact geometry above for the
shapes there whose bounding circles come within range. A read then costs time in proportion to
the sensors plus the (sensor, nearby shape) pairs: linear in the vehicles at fixed density,
growing as their square at fixed world size (each sensor really has more neighbours); memory is
a few numbers per sensor and per shape, never per pair. Large banks share the sensors among the
machine's cores, each sensor read whole by one thread, so the readings do not depend on how
many threads ran.
"""
