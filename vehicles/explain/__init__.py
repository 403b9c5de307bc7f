"""Why and what if: a vehicle's reasons at any step, and an edit's future before it is made.

- :mod:`vehicles.explain.why`: one vehicle at one motion step: what each sensor read and saw,
  every node's output, every wire's value, every effector's value and the force it gave.
- :mod:`vehicles.explain.at_step`: the same for any step of a replay, seeking its playback.
- :mod:`vehicles.explain.ghost`: the next seconds of a world with and without a pending change,
  run on copies by the run service, and where the paths part.
- :mod:`vehicles.explain.whatif`: a replay's future from a step with and without commands.

Nothing here imports pygame: the window draws what these return.
"""
