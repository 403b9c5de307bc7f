"""A click on a trail names a moment: the vehicle and the motion step it was there.

In the play screen, while the world is paused, a click on a point of a vehicle's trail opens
the replay player at that step with that vehicle's Why panel shown
(:meth:`~vehicles.frontend.screens.replay.ReplayScreen.explain`); Back returns to the play
screen as it was, the network editor open again on the vehicle it showed. The replay player,
not the play screen, answers because explaining a past step needs the world as it was then,
which only the run's replay re-simulates (its playback seeks from kept copies of the world);
the player also has the scrub bar to step around that moment and the network, read-only, with
its values at that step.
"""

from __future__ import annotations

from collections.abc import Collection
from typing import TYPE_CHECKING

from vehicles.frontend.camera import Camera
from vehicles.frontend.trails import TRAIL_PICK_PIXELS
from vehicles.frontend.view import WorldView

if TYPE_CHECKING:
    from vehicles.frontend.screens.play import PlayScreen


def trail_step(
    view: WorldView, camera: Camera, pixel: tuple[int, int], names: Collection[str] | None = None
) -> tuple[str, int] | None:
    """The vehicle (of ``names``, default every one) whose trail passes nearest ``pixel``,
    within :data:`TRAIL_PICK_PIXELS`, and the motion step it was there; or None."""
    moving = view.world.moving
    columns = [
        k for k, o in enumerate(moving) if o.has_network and (names is None or o.name in names)
    ]
    reach = TRAIL_PICK_PIXELS / camera.zoom
    hit = view.trails.nearest(camera.to_world(pixel), reach, columns)
    return None if hit is None else (moving[hit[0]].name, hit[1])


def explain_trail(screen: PlayScreen, pixel: tuple[int, int]) -> bool:
    """While the world is paused, a click at ``pixel`` on a vehicle's trail opens the replay
    player there with the vehicle's Why panel; whether it did."""
    if not screen.clock.paused:
        return False
    hit = trail_step(screen.view, screen.camera, pixel)
    if hit is None:
        return False
    name, step = hit
    editing = screen.editor.vehicle if screen.editor is not None else None
    app = screen.app

    def back() -> None:
        app.switch(screen)
        if editing is not None and editing in screen.world.by_name:
            screen.open_editor(editing)

    player = app.watch(screen.play.run.replay(), screen.play.source, back)
    player.explain(name, step)
    return True
