"""Sensors (paper 2.1), read for every vehicle at once.

This docstring is the one statement of the sensing laws (``levels/README.md`` repeats them for
level authors); :mod:`vehicles.sensing.sector` and :mod:`vehicles.sensing.bank` implement them.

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
nothing is in range the direction is the zero vector.
"""
