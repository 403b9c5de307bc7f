"""Sensors (paper 2.1), read for every vehicle at once.

What a sensor senses: each other object whose *nearest point* lies within the sensor's linear
range (``range = [minimum, maximum]``, world units, measured from the sensor's position to the
nearest point of the other object's shape, not its centre) and within its angular range
(``angle``, the half-width in degrees either side of the sensor's axis). A sensor never senses
its own body. Distance and proximity sensors sense solid things (obstacles, walls, props and
other vehicles); quality sensors sense every object, goal regions included, whose qualities
match their filter.

How strongly: ``scale = [at minimum, at maximum]`` is interpolated linearly over the range, so
``[1, 0]`` (the default for proximity and quality sensors) weakens a stimulus to nothing at the
maximum range; ``falloff`` (0 to 1) also weakens it linearly off the axis, to ``1 - falloff`` at
the edge of the angular range. A quality sensor further multiplies by the object's *match*
with its filter (0 to 1, see :class:`vehicles.level.schema.QualityFilter`).

What each kind reads, as a scalar and a unit direction (body frame, toward the stimulus):

==========  =====================================  ===============================
kind        ``mode = "nearest"``                   nothing in range
==========  =====================================  ===============================
distance    distance to the nearest object, times  ``maximum * scale_at_maximum``
            the scale there (default scale 1, so   (the maximum range by default)
            the raw distance)
proximity   the stimulus of the nearest object:    0
            near 1, far 0 by default
quality     the stimulus of the nearest matching   0
            object, times its match
==========  =====================================  ===============================

With ``mode = "average"`` the reading is the mean over every object in range instead (the mean
scaled distance, or the mean stimulus), and the direction the stimulus-weighted mean direction.
When nothing is in range the direction is the zero vector. An object touching the sensor (at
distance 0) is sensed whatever its bearing, in the direction of its centre.
"""
