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
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pygame

from vehicles.frontend.camera import Camera
from vehicles.frontend.trails import TrailLayer, Trails
from vehicles.world.frames import body_to_world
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
    """What the view draws besides the objects (the paper's display characteristics)."""

    trails: bool = True
    sensor_lines: bool = True
    effector_lines: bool = True
    ranges: bool = True
    labels: bool = False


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

    def before_step(self) -> None:
        """Remember the poses before a step, to interpolate between them."""
        now = self.world.readout()
        self.previous = (now.position.copy(), now.angle.copy())

    def after_step(self) -> None:
        self.trails.record(self.world.readout().position)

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
        surface.fill(BACKGROUND, clip)
        position, angle = self.poses(fraction)
        self._draw_border(surface)
        for obj in self.world.objects:
            if obj.role in ("obstacle", "region"):
                self._draw_fixed(surface, obj)
        if self.options.trails:
            self._draw_trails(surface)
        if self.options.ranges and self.selected in self.world.by_name:
            self._draw_ranges(surface, position, angle)
        self._draw_moving(surface, position, angle)
        if self.options.sensor_lines or self.options.effector_lines:
            self._draw_lines(surface, position, angle)
        if self.options.labels:
            self._draw_labels(surface, position)
        surface.set_clip(None)

    def _draw_border(self, surface: pygame.Surface) -> None:
        w, h = self.world.spec.size
        corners = self.camera.to_screen(np.array([[0, 0], [w, 0], [w, h], [0, h]]))
        pygame.draw.lines(surface, BORDER, True, corners.tolist(), 2)

    def _outline(self, shape, position, heading, scale: float = 1.0) -> list | None:
        """Screen polygon of a polygon shape at a pose (radians), ``scale`` times its size;
        None for a circle."""
        verts = [(x * scale, y * scale) for x, y in shape.vertices()]
        if not verts:
            return None
        c, s = math.cos(heading), math.sin(heading)
        world = [(position[0] + c * x - s * y, position[1] + s * x + c * y) for x, y in verts]
        return self.camera.to_screen(np.array(world)).tolist()

    def _draw_fixed(self, surface: pygame.Surface, obj) -> None:
        colour = pygame.Color(obj.colour)
        region = obj.role == "region"
        polygon = self._outline(obj.shape, obj.position, math.radians(obj.heading))
        centre = self.camera.point_to_screen(obj.position)
        radius = max(obj.shape.circle * self.camera.zoom, 1) if polygon is None else 0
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

    def _tint(self, surface, colour: pygame.Color, polygon, centre, radius: float) -> None:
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

    def _highlight(self, surface, position, radius) -> None:
        centre = self.camera.point_to_screen(tuple(position))
        pygame.draw.circle(surface, SELECTED_COLOUR, centre, radius * self.camera.zoom + 5, 1)

    def glyph_scale(self) -> np.ndarray:
        """``(B,)`` how many times its size each moving body is drawn: 1, or more for a
        vehicle that would be drawn under :data:`MIN_VEHICLE_PIXELS` across."""
        moving = self.world.moving
        radius = np.array([o.shape.bounding_radius() for o in moving], dtype=float)
        vehicle = np.array([o.controller >= 0 for o in moving], dtype=bool)
        drawn = np.maximum(2.0 * radius * self.camera.zoom, 1e-9)
        return np.where(vehicle, np.maximum(1.0, MIN_VEHICLE_PIXELS / drawn), 1.0)

    def _draw_moving(self, surface: pygame.Surface, position, angle) -> None:
        cam = self.camera
        moving = self.world.moving
        scale = self.glyph_scale()
        radius = np.array([o.shape.bounding_radius() for o in moving]) * scale
        nose = position + np.stack((np.cos(angle), np.sin(angle)), axis=1) * radius[:, None]
        centres = cam.to_screen(position).tolist()
        noses = cam.to_screen(nose).tolist()
        pixels = np.maximum(radius * cam.zoom, 2.0).tolist()
        circle, line, polygon = pygame.draw.circle, pygame.draw.line, pygame.draw.polygon
        for obj, centre, tip, r in zip(moving, centres, noses, pixels, strict=True):
            colour = obj.colour
            if obj.shape.circle is not None:
                circle(surface, colour, centre, r)
                line(surface, BACKGROUND, centre, tip, 2)
            else:
                i = obj.body_index
                shape = self._outline(obj.shape, position[i], angle[i], float(scale[i]))
                polygon(surface, colour, shape)
        if self.selected in self.world.by_name:
            obj = self.world.by_name[self.selected]
            if obj.body_index >= 0:
                i = obj.body_index
                self._highlight(surface, position[i], obj.shape.bounding_radius() * scale[i])

    def _draw_lines(self, surface: pygame.Surface, position, angle) -> None:
        icons = self.camera.zoom >= ICON_MIN_ZOOM
        now = self.world.readout()
        if self.options.sensor_lines and now.sensors.count:
            self._part_lines(surface, now.sensors, position, angle, SENSOR_COLOUR, icons, False)
        if self.options.effector_lines and now.effectors.count:
            self._part_lines(surface, now.effectors, position, angle, EFFECTOR_COLOUR, icons, True)

    def _part_lines(
        self, surface, parts: PartsReadout, position, angle, colour, icons, square
    ) -> None:
        """Icons and intensity lines of sensors or effectors on the (interpolated) poses."""
        origin, heading = body_to_world(position, angle, parts.body, parts.local_position)
        centre = position[parts.body]
        origin = centre + (origin - centre) * self.glyph_scale()[parts.body][:, None]
        axis = heading + parts.local_angle + np.where(parts.backward, math.pi, 0.0)
        self._rays(surface, origin, axis, parts.intensity, colour, icons, square)

    def _rays(self, surface, origin, axis, intensity, colour, icons, square) -> None:
        cam = self.camera
        tips = (
            origin
            + np.stack((np.cos(axis), np.sin(axis)), axis=1) * (LINE_LENGTH * intensity)[:, None]
        )
        start = cam.to_screen(origin).tolist()
        end = cam.to_screen(tips).tolist()
        shade = colour[None, :] * (MIN_BRIGHTNESS + (1 - MIN_BRIGHTNESS) * intensity)[:, None]
        shades = shade.astype(int).tolist()
        lit = (intensity > 0).tolist()
        line = pygame.draw.line
        for a, b, c, on in zip(start, end, shades, lit, strict=True):
            if on:
                line(surface, c, a, b, 2)
        if icons:
            icon = colour.tolist()
            if square:
                side = EFFECTOR_ICON_PIXELS
                for a in start:
                    box = (a[0] - side / 2, a[1] - side / 2, side, side)
                    surface.fill(icon, box)
                    pygame.draw.rect(surface, ICON_OUTLINE, box, 1)
            else:
                for a in start:
                    pygame.draw.circle(surface, icon, a, SENSOR_ICON_PIXELS)
                    pygame.draw.circle(surface, ICON_OUTLINE, a, SENSOR_ICON_PIXELS, 1)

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

    def _draw_ranges(self, surface: pygame.Surface, position, angle) -> None:
        """Each sensor's range as a tinted wedge (or ring), inside the world only; a range
        that looks all around (paper: a sensor that sees everywhere) is an outline, so that
        it does not tint the whole view."""
        obj = self.world.by_name[self.selected]
        if not obj.sensors:
            return
        overlay = pygame.Surface(surface.get_size(), pygame.SRCALPHA)
        overlay.set_clip(self.world_rect())
        i = obj.body_index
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
            outline = self.camera.to_screen(ring).tolist()
            if sensor.angle < WIDE_HALF_ANGLE:
                pygame.draw.polygon(overlay, RANGE_COLOUR, outline)
            pygame.draw.polygon(overlay, RANGE_EDGE, outline, 1)
        surface.blit(overlay, (0, 0))

    def _draw_labels(self, surface: pygame.Surface, position) -> None:
        if self._font is None:
            self._font = pygame.font.Font(None, 18)
        for obj in self.world.objects:
            if obj.role == "wall":
                continue
            label = self._labels.get(obj.name)
            if label is None:
                label = self._font.render(obj.name, True, LABEL_COLOUR)
                self._labels[obj.name] = label
            where = position[obj.body_index] if obj.body_index >= 0 else obj.position
            x, y = self.camera.point_to_screen(tuple(where))
            radius = obj.shape.bounding_radius() * self.camera.zoom if obj.shape else 0
            surface.blit(label, (x - label.get_width() / 2, y - radius - 16))

    # -- picking -------------------------------------------------------------------------

    def pick(self, pixel: tuple[float, float]) -> str | None:
        """The name of the object under a screen pixel, moving objects first."""
        wx, wy = self.camera.to_world(pixel)
        slack = 4.0 / self.camera.zoom  # a few pixels of grace
        best, best_d = None, math.inf
        position = self.world.readout().position
        for obj in self.world.objects:
            if obj.role == "wall" or obj.shape is None:
                continue
            centre = position[obj.body_index] if obj.body_index >= 0 else obj.position
            d = math.hypot(wx - centre[0], wy - centre[1]) - obj.shape.bounding_radius()
            rank = d - (1000.0 if obj.body_index >= 0 else 0.0) * (d <= slack)
            if d <= slack and rank < best_d:
                best, best_d = obj.name, rank
        return best
