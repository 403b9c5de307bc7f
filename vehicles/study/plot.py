"""The plot of a sweep: each measure against the first varied value, error bars over seeds.

matplotlib is an optional extra (``pip install -e ".[plot]"``); it is imported only when a plot
is asked for, and drawn on a bare ``Figure`` with the Agg canvas (no pyplot, no global figure
state). Each further varied path makes one line per combination of its values.

The x axis is the first path's value when it is a number; when its values are lists that
differ in one place only (``[0, 25]``, ``[0, 80]``: a range's maximum), it is that element;
otherwise the values are shown as labels in order.
"""

from __future__ import annotations

import io
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from vehicles.atomic import write_atomic
from vehicles.errors import InputError, Problem
from vehicles.study.stats import MEASURES, Summary

INSTALL_HINT = 'install the plot extra: pip install -e ".[plot]"'
#: The panels, in order: success rate, then these measures.
PANELS = ("time_to_goal", "collisions", "path_mean", "path_max", "goal_distance")
PANEL_COLUMNS = 3
PANEL_SIZE = (4.2, 3.2)  # inches per panel, width and height
DPI = 100
CAP_SIZE = 3  # points, the error bars' caps


def require_matplotlib(target: str) -> None:
    """Fail early, before any run, when a plot is asked for and matplotlib is missing.

    Raises:
        InputError: naming the plot file and the extra to install.
    """
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise InputError(target, [Problem((), INSTALL_HINT)]) from None


def is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def axis_values(texts: Sequence[str], path: str) -> tuple[list[float], str, list[str] | None]:
    """x positions for the values (TOML text) of a path, the axis label and tick labels (None
    when the values themselves are the positions)."""
    values = [json.loads(t) for t in texts]
    if all(is_number(v) for v in values):
        return [float(v) for v in values], path, None
    if all(isinstance(v, list) and v and all(is_number(x) for x in v) for v in values):
        lengths = {len(v) for v in values}
        if len(lengths) == 1:
            varying = [i for i in range(lengths.pop()) if len({v[i] for v in values}) > 1]
            if len(varying) == 1:
                i = varying[0]
                return [float(v[i]) for v in values], f"{path}[{i}]", None
    return [float(i) for i in range(len(values))], path, list(texts)


def plot_summaries(paths: Sequence[str], summaries: Sequence[Summary], target: str) -> None:
    """Draw success rate and every measure against the first path and write a PNG atomically.

    Args:
        paths: the varied paths; the first is the x axis.
        summaries: one per combination.
        target: the PNG file.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    first = list(dict.fromkeys(s.values[0] for s in summaries))
    xs, label, ticks = axis_values(first, paths[0])
    position = dict(zip(first, xs, strict=True))
    series: dict[tuple[str, ...], list[Summary]] = {}
    for s in summaries:
        series.setdefault(s.values[1:], []).append(s)
    panels = 1 + len(PANELS)
    rows = -(-panels // PANEL_COLUMNS)
    figure = Figure(figsize=(PANEL_SIZE[0] * PANEL_COLUMNS, PANEL_SIZE[1] * rows), dpi=DPI)
    FigureCanvasAgg(figure)
    axes = figure.subplots(rows, PANEL_COLUMNS, squeeze=False).ravel()
    for rest, members in series.items():
        name = ", ".join(f"{p}={v}" for p, v in zip(paths[1:], rest, strict=True)) or None
        x = [position[m.values[0]] for m in members]
        axes[0].errorbar(
            x,
            [m.success_rate for m in members],
            yerr=[m.success_sd for m in members],
            marker="o",
            capsize=CAP_SIZE,
            label=name,
        )
        for ax, measure in zip(axes[1:], PANELS, strict=False):
            points = [(xi, m.measures[measure]) for xi, m in zip(x, members, strict=True)]
            shown = [(xi, s) for xi, s in points if s is not None]
            ax.errorbar(
                [xi for xi, _ in shown],
                [s.mean for _, s in shown],
                yerr=[s.sd for _, s in shown],
                marker="o",
                capsize=CAP_SIZE,
                label=name,
            )
    axes[0].set_ylabel("success rate")
    axes[0].set_ylim(-0.05, 1.05)
    for ax, measure in zip(axes[1:], PANELS, strict=False):
        ax.set_ylabel(MEASURES[measure])
    for ax in axes[:panels]:
        ax.set_xlabel(label)
        ax.grid(alpha=0.3)
        if ticks is not None:
            ax.set_xticks(xs, ticks)
        if len(series) > 1:
            ax.legend(fontsize="small")
    for ax in axes[panels:]:
        ax.set_visible(False)
    runs = max((s.runs for s in summaries), default=0)
    figure.suptitle(f"sweep of {paths[0]}: mean ± sd over {runs} seeds")
    figure.tight_layout()
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png")
    write_atomic(Path(target), buffer.getvalue())
