"""Schematic diagrams as data: a table of drawn elements, and the renderer that draws it.

The schematic figures (S1, S2, S4) build their drawing as tables so they follow the figure
contract like the data figures: ``compute`` returns

``elements`` (columns :data:`ELEMENT_COLUMNS`)
    one row per drawn element, in drawing order, with ``kind`` one of :data:`KINDS`:

    ``panel``      axes extent (x0, y0)-(x1, y1) in drawing units, ``text`` = the panel title
    ``rect``       rectangle with corners (x0, y0), (x1, y1)
    ``ellipse``    ellipse inscribed in the box (x0, y0)-(x1, y1)
    ``line``       segment (x0, y0)-(x1, y1)
    ``arrow``      arrow from (x0, y0) to its head at (x1, y1)
    ``dimension``  double-headed arrow (a length marker) between (x0, y0) and (x1, y1)
    ``text``       ``text`` anchored at (x0, y0) by ``ha``/``va``; a ``facecolor`` puts a box behind it
    ``charge``     a charge sign ``text`` ("+" or "-") in a circle centred at (x0, y0)
    ``profile``    the curve named ``text`` (a line), filled with ``facecolor`` down/up to the level y0
    ``polygon``    the closed curve named ``text``, filled

    Colours are matplotlib colour names (no "#": the CSV comment character), sizes in points.

``curves`` (columns :data:`CURVE_COLUMNS`), when the drawing has curves
    the points (x, y) of each curve, named by ``curve`` within its ``panel``.

:func:`draw_schematic` turns these tables into a Figure: one equal-aspect axes per panel,
arranged by a mosaic of panel names.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.patches import Ellipse, Polygon, Rectangle

from compare.style import figure

ELEMENT_COLUMNS = ("panel", "kind", "x0", "y0", "x1", "y1", "text", "facecolor", "edgecolor",
                   "linewidth", "linestyle", "hatch", "fontsize", "ha", "va", "rotation", "zorder")
"""Columns of the ``elements`` table (see the module docstring for their meaning)."""

CURVE_COLUMNS = ("panel", "curve", "x", "y")
"""Columns of the ``curves`` table."""

_TEXT_COLUMNS = ("panel", "kind", "text", "facecolor", "edgecolor", "linestyle", "hatch", "ha", "va")

KINDS = ("panel", "rect", "ellipse", "line", "arrow", "dimension", "text", "charge", "profile", "polygon")
"""Element kinds the renderer draws."""

TEXT_SIZE = 7.0
"""Default label size in points (the style's tick-label size)."""

_NAN = float("nan")


def element(panel: str, kind: str, x0: float, y0: float, x1: float = _NAN, y1: float = _NAN, *,
            text: str = "", facecolor: str = "none", edgecolor: str = "black", linewidth: float = 0.7,
            linestyle: str = "-", hatch: str = "", fontsize: float = TEXT_SIZE, ha: str = "center",
            va: str = "center", rotation: float = 0.0, zorder: float = 2.0) -> dict:
    """One row of the ``elements`` table; the named helpers below are the usual way to call it."""
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
    return {"panel": panel, "kind": kind, "x0": float(x0), "y0": float(y0), "x1": float(x1),
            "y1": float(y1), "text": text, "facecolor": facecolor, "edgecolor": edgecolor,
            "linewidth": float(linewidth), "linestyle": linestyle, "hatch": hatch,
            "fontsize": float(fontsize), "ha": ha, "va": va, "rotation": float(rotation),
            "zorder": float(zorder)}


def panel(name: str, x0: float, y0: float, x1: float, y1: float, title: str) -> dict:
    """The extent of panel ``name`` in drawing units, with its title (e.g. "A  Finger")."""
    return element(name, "panel", x0, y0, x1, y1, text=title, zorder=0.0)


def rect(name: str, x0: float, y0: float, x1: float, y1: float, facecolor: str, **style) -> dict:
    """A filled rectangle with corners (x0, y0) and (x1, y1)."""
    return element(name, "rect", x0, y0, x1, y1, facecolor=facecolor, **style)


def label(name: str, x: float, y: float, text: str, **style) -> dict:
    """A text label anchored at (x, y)."""
    return element(name, "text", x, y, text=text, **{"zorder": 5.0, **style})


def arrow(name: str, x0: float, y0: float, x1: float, y1: float, **style) -> dict:
    """An arrow from (x0, y0) to its head at (x1, y1)."""
    return element(name, "arrow", x0, y0, x1, y1, **{"zorder": 4.0, **style})


def dimension(name: str, x0: float, y0: float, x1: float, y1: float, **style) -> dict:
    """A double-headed length marker between (x0, y0) and (x1, y1)."""
    return element(name, "dimension", x0, y0, x1, y1, **{"zorder": 4.0, **style})


def line(name: str, x0: float, y0: float, x1: float, y1: float, **style) -> dict:
    """A straight segment."""
    return element(name, "line", x0, y0, x1, y1, **{"zorder": 3.0, **style})


def charge(name: str, x: float, y: float, sign: str, size: float = 5.5) -> dict:
    """A charge: "+" (red) or "-" (blue) in a small circle centred at (x, y), ``size`` in points."""
    if sign not in ("+", "-"):
        raise ValueError(f"sign must be '+' or '-', got {sign!r}")
    color = "firebrick" if sign == "+" else "navy"
    return element(name, "charge", x, y, text=sign, facecolor="white", edgecolor=color,
                   fontsize=size, linewidth=0.6, zorder=6.0)


def curve(name: str, curve_name: str, x: np.ndarray, y: np.ndarray) -> pd.DataFrame:
    """The points of a curve, as rows of the ``curves`` table."""
    x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    return pd.DataFrame({"panel": name, "curve": curve_name, "x": x.ravel(), "y": y.ravel()},
                        columns=list(CURVE_COLUMNS))


def schematic_data(elements: Sequence[dict], curves: Sequence[pd.DataFrame] = ()) -> dict[str, pd.DataFrame]:
    """Assemble the tables returned by a schematic's ``compute``: ``elements`` (+ ``curves``)."""
    data = {"elements": pd.DataFrame(list(elements), columns=list(ELEMENT_COLUMNS))}
    if curves:
        data["curves"] = pd.concat(list(curves), ignore_index=True)
    return data


def rough_profile(x: np.ndarray, amplitude: float, period: float, phase: float = 0.0) -> np.ndarray:
    """A deterministic multiscale profile for drawings: four harmonics of ``period``, ratio 2.2.

    Harmonic k has wavelength ``period / 2.2**k`` and amplitude ``amplitude * 0.5**k`` (a
    self-affine-looking line with Hurst exponent ~0.9); the phases are fixed, so the drawing is
    the same on every run.  Returns heights of zero mean over one ``period`` of the fundamental.
    """
    x = np.asarray(x, dtype=float)
    harmonics = np.arange(4)
    k = 2.0 * np.pi * 2.2 ** harmonics[:, None] / period
    phases = phase + np.array([0.0, 1.3, 2.9, 4.4])[:, None]
    return amplitude * np.sum(0.5 ** harmonics[:, None] * np.sin(k * x + phases), axis=0) / 1.4


def draw_schematic(data: dict[str, pd.DataFrame], mosaic: Sequence[Sequence[str]],
                   width: str | float = "double") -> Figure:
    """Draw the ``elements`` (and ``curves``) tables into a Figure laid out as ``mosaic``.

    Parameters
    ----------
    data : dict
        The tables of :func:`schematic_data`.
    mosaic : list of lists of str
        Panel names per row, e.g. ``[["A", "B"], ["C", "D"]]``; panels in one column share a
        width and panels in one row a height (taken from their extents).
    width : {"single", "double"} or float
        Figure width (see :func:`compare.style.figure`); the height follows from the extents.
    """
    # tables read back from CSV have NaN for empty text: restore ""
    elements = data["elements"].astype(dict.fromkeys(_TEXT_COLUMNS, object))
    elements = elements.fillna(dict.fromkeys(_TEXT_COLUMNS, ""))
    curves = data.get("curves", pd.DataFrame(columns=list(CURVE_COLUMNS)))
    extents = {row.panel: row for row in elements[elements.kind == "panel"].itertuples()}
    widths = [extents[name].x1 - extents[name].x0 for name in mosaic[0]]
    heights = [extents[row[0]].y1 - extents[row[0]].y0 for row in mosaic]
    aspect = 1.12 * sum(heights) / sum(widths)  # room for the panel titles
    fig = figure(width, aspect=aspect)
    axes = fig.subplot_mosaic([list(row) for row in mosaic], width_ratios=widths, height_ratios=heights)
    for name, ax in axes.items():
        extent = extents[name]
        ax.set_xlim(extent.x0, extent.x1)
        ax.set_ylim(extent.y0, extent.y1)
        ax.set_aspect("equal")
        ax.set_axis_off()
        ax.set_title(extent.text, loc="left", fontsize=8.0, fontweight="bold")
        own_curves = curves[curves.panel == name]
        for row in elements[(elements.panel == name) & (elements.kind != "panel")].itertuples():
            _draw(ax, row, own_curves)
    return fig


def _draw(ax, row, curves: pd.DataFrame) -> None:
    line_style = {"linewidth": row.linewidth, "linestyle": row.linestyle, "zorder": row.zorder}
    box = {"facecolor": row.facecolor, "edgecolor": row.edgecolor, "hatch": row.hatch or None, **line_style}
    if row.kind == "rect":
        ax.add_patch(Rectangle((row.x0, row.y0), row.x1 - row.x0, row.y1 - row.y0, **box))
    elif row.kind == "ellipse":
        ax.add_patch(Ellipse(((row.x0 + row.x1) / 2, (row.y0 + row.y1) / 2), row.x1 - row.x0,
                             row.y1 - row.y0, **box))
    elif row.kind == "line":
        ax.plot([row.x0, row.x1], [row.y0, row.y1], color=row.edgecolor, **line_style)
    elif row.kind in ("arrow", "dimension"):
        head = "-|>" if row.kind == "arrow" else "<|-|>"
        ax.annotate("", xy=(row.x1, row.y1), xytext=(row.x0, row.y0), zorder=row.zorder,
                    arrowprops={"arrowstyle": head, "color": row.edgecolor, "linewidth": row.linewidth,
                                "shrinkA": 0.0, "shrinkB": 0.0, "mutation_scale": 6.0})
    elif row.kind == "text":
        frame = None if row.facecolor == "none" else {"boxstyle": "square,pad=0.12",
                                                      "facecolor": row.facecolor, "edgecolor": "none"}
        ax.text(row.x0, row.y0, row.text, fontsize=row.fontsize, ha=row.ha, va=row.va,
                rotation=row.rotation, color=row.edgecolor, zorder=row.zorder, bbox=frame)
    elif row.kind == "charge":
        ax.plot(row.x0, row.y0, marker="o", markersize=row.fontsize * 1.45, markerfacecolor=row.facecolor,
                markeredgecolor=row.edgecolor, markeredgewidth=row.linewidth, zorder=row.zorder)
        ax.text(row.x0, row.y0, "\u2212" if row.text == "-" else "+", fontsize=row.fontsize, ha="center",
                va="center_baseline", color=row.edgecolor, fontweight="bold", zorder=row.zorder + 0.1)
    else:  # profile or polygon: a named curve
        points = curves[curves.curve == row.text]
        if points.empty:
            raise ValueError(f"panel {row.panel}: no curve named {row.text!r}")
        if row.kind == "profile":
            ax.fill_between(points.x, points.y, row.y0, facecolor=row.facecolor, edgecolor="none",
                            zorder=row.zorder)
            ax.plot(points.x, points.y, color=row.edgecolor, **line_style)
        else:
            ax.add_patch(Polygon(np.column_stack([points.x, points.y]), closed=True, **box))
