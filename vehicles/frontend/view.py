"""Drawing the world (paper 3, Figure 2): shapes, icons, intensity lines, trails and ranges.

Every vehicle shows an icon for each sensor (a dot) and each effector (a small square); a line
leaves each icon whose length and brightness show the current intensity: along the sensor's
axis for the stimulus it feels, and backward from a motor (like a jet) for the push it gives.
Intensities are 0 to 1: a proximity or quality sensor's reading, a distance sensor's nearness
``1 - reading / maximum range``, a motor's ``|value| / limit``.

Readable at any zoom: a vehicle is drawn at least :data:`MIN_VEHICLE_PIXELS` across (when the
world is fitted small, its body and the places of its sensors and motors are scaled up about
its centre: a glyph, not its physical size, which ``Labels`` and picking keep); sensors are
round cyan eyes and motors square orange jets, both outlined dark. Regions are tinted inside
their outline; obstacles have a light edge.

Fast with thousands of vehicles: every pose, part and line end is placed in one numpy
transform for all vehicles; bodies and icons off the screen are left out; the lines and noses
are drawn in one call (:mod:`vehicles.frontend.raster`), discs and icons are stamped from
pictures drawn once (:mod:`vehicles.frontend.sprites`), and the fixed objects are drawn on a
layer kept until the camera or they change.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pygame

from vehicles.explain.ghost import DEFAULT_SECONDS
from vehicles.frontend.camera import Camera
from vehicles.frontend.palette import Palette
from vehicles.frontend.raster import draw_segments, stamp_pictures
from vehicles.frontend.sprites import SpriteCache, disc_corners
from vehicles.frontend.trails import TrailLayer, Trails
from vehicles.level.schema import ShapeSpec
from vehicles.play.ghosting import next_choice
from vehicles.world.frames import body_to_world
from vehicles.world.objects import WorldObject
from vehicles.world.readout import PartsReadout
from vehicles.world.world import World

BACKGROUND = (18, 20, 28)
BORDER = (90, 94, 110)
SENSOR_COLOUR = np.array([120, 220, 255])
EFFECTOR_COLOUR = np.array([255, 150, 60])
RANGE_COLOUR = (120, 220, 255, 28)
RANGE_EDGE = (120, 220, 255, 110)
SELECTED_COLOUR = (255, 255, 255)
LABEL_COLOUR = (220, 220, 230)
LINE_LENGTH = 28.0  # world units of a line at full intensity
LINE_PIXELS = 2  # width of an intensity line
NOSE_PIXELS = 2  # width of a round body's nose line
MIN_BRIGHTNESS = 0.25  # of a line at zero intensity
ICON_MIN_ZOOM = 0.6  # below this zoom, icons are left out (they would be a pixel)
WEDGE_SEGMENTS = 24  # segments of a drawn range wedge's arcs
WIDE_HALF_ANGLE = 90.0  # degrees: a range at least this wide each side is drawn as an outline
MIN_VEHICLE_PIXELS = 26.0  # a vehicle is drawn at least this wide across, pixels
SENSOR_ICON_PIXELS = 4  # radius of a sensor's eye, pixels
EFFECTOR_ICON_PIXELS = 8  # side of a motor's square, pixels
ICON_OUTLINE = (10, 12, 16)
REGION_TINT_ALPHA = 40  # of a region's colour inside its outline
REGION_EDGE_PIXELS = 3
OBSTACLE_EDGE = (205, 210, 225)


@dataclass
class DisplayOptions:
    """What the view draws besides the objects (the paper's display characteristics), and how
    far ahead the ghost of a pending change looks (simulated seconds, 0: no ghost; one of
    :data:`~vehicles.play.ghosting.GHOST_CHOICES`)."""

    trails: bool = True
    sensor_lines: bool = True
    effector_lines: bool = True
    ranges: bool = True
    labels: bool = False
    ghost_seconds: float = DEFAULT_SECONDS

    def next_ghost(self) -> None:
        """The next look-ahead of the ghost (the control panel's Ghost button)."""
        self.ghost_seconds = next_choice(self.ghost_seconds)


@dataclass(frozen=True)
class BodyTable:
    """What the view needs of every moving body's shape, read once per change of the world.

    Attributes:
        revision: the world's revision it was read at.
        radius: ``(B,)`` bounding radius, world units.
        vehicle: ``(B,)`` True for a body with a controller (drawn as a readable glyph).
        circle: ``(B,)`` True for a round body (drawn as a disc with a nose).
    """

    revision: int
    radius: np.ndarray
    vehicle: np.ndarray
    circle: np.ndarray


def _bounding_radius(obj: WorldObject) -> float:
    return obj.shape.bounding_radius() if obj.shape is not None else 0.0


class WorldView:
    """Draws one world through a camera.

    Args:
        world: the world to draw.
        camera: where to draw it.
    """

    def __init__(self, world: World, camera: Camera) -> None:
        self.world = world
        self.camera = camera
        self.options = DisplayOptions()
        self.trails = Trails(len(world.moving))
        self.trail_layer = TrailLayer()
        now = world.readout()
        self.previous = (now.position.copy(), now.angle.copy())
        self.selected: str | None = None
        self._font: pygame.font.Font | None = None
        self._labels: dict[str, pygame.Surface] = {}
        self._palette = Palette()
        self._sprites = SpriteCache()
        self._table: BodyTable | None = None
        self._fixed_layer: pygame.Surface | None = None
        self._fixed_key: tuple[object, ...] = ()
        self._overlay: pygame.Surface | None = None

    def before_step(self) -> None:
        """Remember the poses before a step, to interpolate between them."""
        now = self.world.readout()
        self.previous = (now.position.copy(), now.angle.copy())

    def after_step(self) -> None:
        self.trails.record(self.world.readout().position, self.world.step_count)

    def poses(self, fraction: float) -> tuple[np.ndarray, np.ndarray]:
        """Moving bodies' positions and angles, interpolated ``fraction`` of the way from the
        last step's start to its end."""
        p0, a0 = self.previous
        now = self.world.readout()
        p1, a1 = now.position, now.angle
        if p0.shape != p1.shape:
            return p1, a1
        turn = (a1 - a0 + math.pi) % (2 * math.pi) - math.pi
        return p0 + (p1 - p0) * fraction, a0 + turn * fraction

    # -- drawing -------------------------------------------------------------------------

    def draw(self, surface: pygame.Surface, fraction: float = 1.0) -> None:
        cam = self.camera
        clip = pygame.Rect(cam.viewport)
        surface.set_clip(clip)
        position, angle = self.poses(fraction)
        self._draw_fixed_layer(surface, clip)
        if self.options.trails:
            self._draw_trails(surface)
        scale = self.glyph_scale()
        if self.options.ranges and self.selected in self.world.by_name:
            self._draw_ranges(surface, self.world.by_name[self.selected], position, angle)
        self._draw_moving(surface, position, angle, scale)
        if self.options.sensor_lines or self.options.effector_lines:
            self._draw_lines(surface, position, angle, scale)
        if self.options.labels:
            self._draw_labels(surface, position)
        surface.set_clip(None)

    def _draw_fixed_layer(self, surface: pygame.Surface, clip: pygame.Rect) -> None:
        """The background, the world's border and the fixed objects, drawn again only when
        the camera, the surface or one of them changes."""
        cam = self.camera
        fixed = [o for o in self.world.objects if o.role in ("obstacle", "region")]
        key = (
            cam.viewport,
            cam.centre,
            cam.zoom,
            surface.get_size(),
            self.world.revision,
            self.world.spec.size,
            self.selected,
            tuple((o.name, o.position, o.heading, o.colour, id(o.shape)) for o in fixed),
        )
        layer = self._fixed_layer
        if layer is None or key != self._fixed_key:
            if layer is None or layer.get_size() != surface.get_size():
                layer = pygame.Surface(surface.get_size())
                self._fixed_layer = layer
            layer.set_clip(clip)
            layer.fill(BACKGROUND, clip)
            self._draw_border(layer)
            for obj in fixed:
                self._draw_fixed(layer, obj)
            self._fixed_key = key
        surface.blit(layer, clip.topleft, area=clip)

    def _draw_border(self, surface: pygame.Surface) -> None:
        w, h = self.world.spec.size
        corners = self.camera.to_screen(np.array([[0, 0], [w, 0], [w, h], [0, h]]))
        pygame.draw.lines(surface, BORDER, True, corners.tolist(), 2)

    def _outline(
        self,
        shape: ShapeSpec,
        position: tuple[float, float] | np.ndarray,
        heading: float,
        scale: float = 1.0,
    ) -> list[list[float]] | None:
        """Screen polygon of a polygon shape at a pose (radians), ``scale`` times its size;
        None for a circle."""
        verts = [(x * scale, y * scale) for x, y in shape.vertices()]
        if not verts:
            return None
        c, s = math.cos(heading), math.sin(heading)
        world = [(position[0] + c * x - s * y, position[1] + s * x + c * y) for x, y in verts]
        outline: list[list[float]] = self.camera.to_screen(np.array(world)).tolist()
        return outline

    def _draw_fixed(self, surface: pygame.Surface, obj: WorldObject) -> None:
        if obj.shape is None:
            return
        colour = pygame.Color(obj.colour)
        region = obj.role == "region"
        polygon = self._outline(obj.shape, obj.position, math.radians(obj.heading))
        centre = self.camera.point_to_screen(obj.position)
        radius = 0.0
        if polygon is None:
            radius = max((obj.shape.circle or 0.0) * self.camera.zoom, 1.0)
        if region:
            self._tint(surface, colour, polygon, centre, radius)
        edge = colour if region else OBSTACLE_EDGE
        width = REGION_EDGE_PIXELS if region else 0
        if polygon is None:
            pygame.draw.circle(surface, colour, centre, radius, width)
            if not region:
                pygame.draw.circle(surface, edge, centre, radius, 1)
        else:
            pygame.draw.polygon(surface, colour, polygon, width)
            if not region:
                pygame.draw.polygon(surface, edge, polygon, 1)
        if obj.name == self.selected:
            self._highlight(surface, obj.position, obj.shape.bounding_radius())

    def _tint(
        self,
        surface: pygame.Surface,
        colour: pygame.Color,
        polygon: list[list[float]] | None,
        centre: tuple[float, float],
        radius: float,
    ) -> None:
        """A region's inside, tinted in its colour (drawn on a layer just its size)."""
        if polygon is None:
            box = pygame.Rect(0, 0, 2 * radius + 2, 2 * radius + 2)
            box.center = (round(centre[0]), round(centre[1]))
        else:
            xs, ys = [p[0] for p in polygon], [p[1] for p in polygon]
            box = pygame.Rect(min(xs), min(ys), max(xs) - min(xs) + 2, max(ys) - min(ys) + 2)
        box = box.clip(pygame.Rect(self.camera.viewport))
        if box.width <= 0 or box.height <= 0:
            return
        tint = pygame.Surface(box.size, pygame.SRCALPHA)
        shade = (colour.r, colour.g, colour.b, REGION_TINT_ALPHA)
        if polygon is None:
            pygame.draw.circle(tint, shade, (centre[0] - box.x, centre[1] - box.y), radius)
        else:
            pygame.draw.polygon(tint, shade, [(x - box.x, y - box.y) for x, y in polygon])
        surface.blit(tint, box.topleft)

    def _highlight(
        self, surface: pygame.Surface, position: tuple[float, float] | np.ndarray, radius: float
    ) -> None:
        centre = self.camera.point_to_screen((float(position[0]), float(position[1])))
        pygame.draw.circle(surface, SELECTED_COLOUR, centre, radius * self.camera.zoom + 5, 1)

    def _body_table(self) -> BodyTable:
        """The moving bodies' shapes, read again only after the world's objects change."""
        table = self._table
        if table is None or table.revision != self.world.revision:
            moving = self.world.moving
            table = BodyTable(
                revision=self.world.revision,
                radius=np.array([_bounding_radius(o) for o in moving], dtype=np.float64),
                vehicle=np.array([o.has_network for o in moving], dtype=bool),
                circle=np.array(
                    [o.shape is not None and o.shape.circle is not None for o in moving],
                    dtype=bool,
                ),
            )
            self._table = table
        return table

    def glyph_scale(self) -> np.ndarray:
        """``(B,)`` how many times its size each moving body is drawn: 1, or more for a
        vehicle that would be drawn under :data:`MIN_VEHICLE_PIXELS` across."""
        table = self._body_table()
        drawn = np.maximum(2.0 * table.radius * self.camera.zoom, 1e-9)
        scale: np.ndarray = np.where(
            table.vehicle, np.maximum(1.0, MIN_VEHICLE_PIXELS / drawn), 1.0
        )
        return scale

    def _on_screen(self, centres: np.ndarray, reach: np.ndarray | float) -> np.ndarray:
        """``(N,)`` whether a circle of ``reach`` pixels about each screen point touches the
        viewport."""
        x, y, w, h = self.camera.viewport
        sx, sy = centres[:, 0], centres[:, 1]
        inside: np.ndarray = (
            (sx + reach >= x) & (sx - reach <= x + w) & (sy + reach >= y) & (sy - reach <= y + h)
        )
        return inside

    def _draw_moving(
        self, surface: pygame.Surface, position: np.ndarray, angle: np.ndarray, scale: np.ndarray
    ) -> None:
        """Every moving body on the screen: a disc with a nose line, or its polygon."""
        cam = self.camera
        moving = self.world.moving
        table = self._body_table()
        radius = table.radius * scale
        centres = cam.to_screen(position)
        pixels = np.maximum(radius * cam.zoom, 2.0)
        visible = self._on_screen(centres, pixels)
        discs = np.flatnonzero(visible & table.circle)
        if discs.size:
            heading = np.stack((np.cos(angle[discs]), np.sin(angle[discs])), axis=1)
            noses = cam.to_screen(position[discs] + heading * radius[discs, None])
            rgb = self._palette.array([o.colour for o in moving])[discs]
            whole = pixels[discs].astype(np.int64)  # pygame truncates a radius
            code = (whole << 24) | (rgb[:, 0] << 16) | (rgb[:, 1] << 8) | rgb[:, 2]
            kinds, which = np.unique(code, return_inverse=True)
            pictures = [
                self._sprites.disc((k >> 16 & 255, k >> 8 & 255, k & 255), k >> 24)
                for k in kinds.tolist()
            ]
            stamp_pictures(
                surface,
                pictures,
                which.reshape(-1),
                disc_corners(centres[discs], whole),
                then=(centres[discs], noses, BACKGROUND, NOSE_PIXELS),
            )
        for i in np.flatnonzero(visible & ~table.circle).tolist():
            obj = moving[i]
            if obj.shape is not None:
                shape = self._outline(obj.shape, position[i], float(angle[i]), float(scale[i]))
                if shape is not None:
                    pygame.draw.polygon(surface, obj.colour, shape)
        if self.selected in self.world.by_name:
            obj = self.world.by_name[self.selected]
            if obj.moves:
                i = obj.body_index
                self._highlight(surface, position[i], float(radius[i]))

    def _draw_lines(
        self, surface: pygame.Surface, position: np.ndarray, angle: np.ndarray, scale: np.ndarray
    ) -> None:
        icons = self.camera.zoom >= ICON_MIN_ZOOM
        now = self.world.readout()
        table = self._body_table()
        reach = (
            table.radius * scale * self.camera.zoom
            + LINE_LENGTH * self.camera.zoom
            + EFFECTOR_ICON_PIXELS
        )
        near = self._on_screen(self.camera.to_screen(position), reach)
        if self.options.sensor_lines and now.sensors.count:
            self._part_lines(
                surface, now.sensors, position, angle, scale, near, SENSOR_COLOUR, icons, False
            )
        if self.options.effector_lines and now.effectors.count:
            self._part_lines(
                surface, now.effectors, position, angle, scale, near, EFFECTOR_COLOUR, icons, True
            )

    def _part_lines(
        self,
        surface: pygame.Surface,
        parts: PartsReadout,
        position: np.ndarray,
        angle: np.ndarray,
        scale: np.ndarray,
        near: np.ndarray,
        colour: np.ndarray,
        icons: bool,
        square: bool,
    ) -> None:
        """Icons and intensity lines of sensors or effectors on the (interpolated) poses of
        the bodies ``near`` the screen."""
        shown = np.flatnonzero(near[parts.body])
        if shown.size == 0:
            return
        body = parts.body[shown]
        origin, heading = body_to_world(position, angle, body, parts.local_position[shown])
        centre = position[body]
        origin = centre + (origin - centre) * scale[body][:, None]
        axis = heading + parts.local_angle[shown] + np.where(parts.backward[shown], math.pi, 0.0)
        self._rays(surface, origin, axis, parts.intensity[shown], colour, icons, square)

    def _rays(
        self,
        surface: pygame.Surface,
        origin: np.ndarray,
        axis: np.ndarray,
        intensity: np.ndarray,
        colour: np.ndarray,
        icons: bool,
        square: bool,
    ) -> None:
        """Lines from ``origin`` (world) along ``axis`` (radians), long and bright with
        ``intensity``, then the parts' icons on top."""
        cam = self.camera
        tips = (
            origin
            + np.stack((np.cos(axis), np.sin(axis)), axis=1) * (LINE_LENGTH * intensity)[:, None]
        )
        start = cam.to_screen(origin)
        lit = intensity > 0
        shade = colour[None, :] * (MIN_BRIGHTNESS + (1 - MIN_BRIGHTNESS) * intensity[lit])[:, None]
        draw_segments(
            surface, start[lit], cam.to_screen(tips[lit]), shade.astype(np.int64), LINE_PIXELS
        )
        if not icons:
            return
        icon = (int(colour[0]), int(colour[1]), int(colour[2]))
        if square:
            side = EFFECTOR_ICON_PIXELS
            picture = self._sprites.square(icon, side, ICON_OUTLINE)
            corners = np.trunc(start - side / 2).astype(np.int64)
        else:
            picture = self._sprites.disc(icon, SENSOR_ICON_PIXELS, ICON_OUTLINE)
            corners = disc_corners(start, SENSOR_ICON_PIXELS)
        stamp_pictures(
            surface,
            [picture],
            np.zeros(len(start), dtype=np.int64),
            corners,
        )

    def _draw_trails(self, surface: pygame.Surface) -> None:
        self.trail_layer.draw(surface, self.trails, self.camera, self.world.moving)

    def world_rect(self) -> pygame.Rect:
        """The world's area on the screen, within the viewport (pixels)."""
        w, h = self.world.spec.size
        corners = self.camera.to_screen(np.array([[0.0, 0.0], [w, h]]))
        left, right = sorted(corners[:, 0].tolist())
        top, bottom = sorted(corners[:, 1].tolist())
        area = pygame.Rect(round(left), round(top), round(right - left), round(bottom - top))
        return area.clip(pygame.Rect(self.camera.viewport))

    def _draw_ranges(
        self, surface: pygame.Surface, obj: WorldObject, position: np.ndarray, angle: np.ndarray
    ) -> None:
        """Each sensor's range as a tinted wedge (or ring), inside the world only; a range
        that looks all around (paper: a sensor that sees everywhere) is an outline, so that
        it does not tint the whole view. Drawn on a kept layer, cleared and added only over
        the wedges' bounding box."""
        if not obj.sensors:
            return
        i = obj.body_index
        outlines: list[tuple[list[list[float]], bool]] = []
        for sensor in obj.sensors:
            origin, axis = body_to_world(
                position, angle, np.array([i]), np.array([sensor.position])
            )
            centre, heading = origin[0], axis[0] + math.radians(sensor.orientation)
            half = math.radians(sensor.angle)
            arc = np.linspace(heading - half, heading + half, WEDGE_SEGMENTS)
            near, far = sensor.range
            outer = centre + far * np.stack((np.cos(arc), np.sin(arc)), axis=1)
            inner = centre + near * np.stack((np.cos(arc[::-1]), np.sin(arc[::-1])), axis=1)
            if near <= 0:
                inner = centre[None, :]
            ring = np.concatenate((outer, inner)) if half < math.pi else outer
            outlines.append((self.camera.to_screen(ring).tolist(), sensor.angle < WIDE_HALF_ANGLE))
        every = np.array([p for outline, _ in outlines for p in outline])
        low, high = np.floor(every.min(axis=0)) - 1, np.ceil(every.max(axis=0)) + 2
        box = pygame.Rect(int(low[0]), int(low[1]), int(high[0] - low[0]), int(high[1] - low[1]))
        box = box.clip(self.world_rect()).clip(surface.get_clip())
        if box.width <= 0 or box.height <= 0:
            return
        overlay = self._overlay
        if overlay is None or overlay.get_size() != surface.get_size():
            overlay = pygame.Surface(surface.get_size(), pygame.SRCALPHA)
            self._overlay = overlay
        overlay.set_clip(box)
        overlay.fill((0, 0, 0, 0), box)
        for outline, tinted in outlines:
            if tinted:
                pygame.draw.polygon(overlay, RANGE_COLOUR, outline)
            pygame.draw.polygon(overlay, RANGE_EDGE, outline, 1)
        surface.blit(overlay, box.topleft, area=box)

    def _draw_labels(self, surface: pygame.Surface, position: np.ndarray) -> None:
        if self._font is None:
            self._font = pygame.font.Font(None, 18)
        for obj in self.world.objects:
            if obj.role == "wall":
                continue
            label = self._labels.get(obj.name)
            if label is None:
                label = self._font.render(obj.name, True, LABEL_COLOUR)
                self._labels[obj.name] = label
            where = position[obj.body_index] if obj.moves else obj.position
            x, y = self.camera.point_to_screen((float(where[0]), float(where[1])))
            radius = obj.shape.bounding_radius() * self.camera.zoom if obj.shape else 0
            surface.blit(label, (x - label.get_width() / 2, y - radius - 16))

    # -- picking -------------------------------------------------------------------------

    def pick(self, pixel: tuple[float, float]) -> str | None:
        """The name of the object under a screen pixel, moving objects first."""
        wx, wy = self.camera.to_world(pixel)
        slack = 4.0 / self.camera.zoom  # a few pixels of grace
        best: str | None = None
        best_d = math.inf
        position = self.world.readout().position
        for obj in self.world.objects:
            if obj.role == "wall" or obj.shape is None:
                continue
            centre = position[obj.body_index] if obj.moves else obj.position
            d = math.hypot(wx - centre[0], wy - centre[1]) - obj.shape.bounding_radius()
            rank = d - (1000.0 if obj.moves else 0.0) * (d <= slack)
            if d <= slack and rank < best_d:
                best, best_d = obj.name, rank
        return best
