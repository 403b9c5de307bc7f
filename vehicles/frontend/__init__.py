"""The game window (pygame-ce and pygame_gui): the only part of Vehicles that imports pygame.

It reads the world's state and changes it only through :mod:`vehicles.commands`:

- :mod:`.clock`: the fixed simulation step, with an accumulator, speed and pause;
- :mod:`.camera`: world to screen and back, zoom and pan;
- :mod:`.view`: drawing the world, its sensor and effector lines, trails and ranges;
- :mod:`.panels`: the animation control panel and the active object panel (paper Figures 3, 4);
- :mod:`.why_panel`, :mod:`.why_trail`: why a vehicle did what it did in a step, and the trail
  click that asks; :mod:`.foresee`, :mod:`.ghost_view`: the ghost of a change being made;
- :mod:`.screens`: title, play and error screens; :mod:`.app`: the window and its loop.
"""
