"""Distortion plots: the selected measure per triangle now, and its max / mean over t.

The per-triangle plot is a bar series by triangle index for meshes up to
``bar_budget`` triangles and a histogram above; hovering a bar names its
triangle (:attr:`DistortionPlots.hovered_triangle`), which the canvas
outlines. The summary plot shows the maximum and mean over t of linear and
ARAP, filled in as the background summary comes (coarse to fine), on a
linear, log or per-method y axis (:data:`app.display.PLOT_AXES`), with a
dark line at the current t; clicking or dragging in it sets t. Values
within :data:`app.limits.NOISE_FLOOR` of a measure's ideal are drawn as the
ideal, so round-off does not fill a chart.
"""

from __future__ import annotations

import numpy as np

import dearpygui.dearpygui as dpg

from ...core import MEASURE_INFO
from ..limits import NOISE_FLOOR
from .canvas_math import denoised

__all__ = ["DistortionPlots", "BAR_BUDGET", "finite_for_plot", "SERIES_COLORS", "T_LINE_COLOR"]

#: Largest mesh shown as one bar per triangle.
BAR_BUDGET = 5_000
HIST_BINS = 40
#: (method, statistic) -> line colour: blue for linear, orange for ARAP, the mean lighter.
SERIES_COLORS = {
    ("linear", "max"): (40, 90, 200, 255), ("linear", "mean"): (120, 160, 235, 255),
    ("arap", "max"): (215, 95, 0, 255), ("arap", "mean"): (245, 170, 90, 255),
}
#: The current-t line: white, unlike every series.
T_LINE_COLOR = (250, 250, 250, 255)
#: The keys' vertical lines in the over-t plot.
KEY_LINE_COLOR = (235, 190, 60, 120)
#: Room left and right of the keys' span (a share of it), so the t line is not on the border at the ends.
T_MARGIN = 0.03


def finite_for_plot(values, high):
    """Replace infinities and NaNs so the plot library can draw the values.

    Parameters
    ----------
    values : array_like
    high : float
        Stand-in for +inf and NaN (e.g. the top of the scale).

    Returns
    -------
    list of float
    """
    v = np.asarray(values, dtype=np.float64)
    return np.nan_to_num(v, nan=high, posinf=high, neginf=-high).tolist()


def _line_theme(color):
    with dpg.theme() as theme:
        with dpg.theme_component(dpg.mvLineSeries):
            dpg.add_theme_color(dpg.mvPlotCol_Line, color, category=dpg.mvThemeCat_Plots)
            dpg.add_theme_style(dpg.mvPlotStyleVar_LineWeight, 2.0, category=dpg.mvThemeCat_Plots)
    return theme


class DistortionPlots:
    """Two plots of the selected distortion measure.

    Parameters
    ----------
    parent : int or str
        Container.
    height : int
        Height of each plot in pixels.
    on_scrub : callable
        Called with a new t when the summary plot is clicked or its t line dragged.
    bar_budget : int
        Meshes with more triangles get a histogram.
    axis_choice : (sequence of str, callable), optional
        The y-axis choices of the over-t plot and what a choice calls;
        shown as a radio row above it (:attr:`axis_radio`).
    """

    def __init__(self, parent, height, on_scrub, bar_budget=BAR_BUDGET, axis_choice=None):
        self.bar_budget = int(bar_budget)
        self._on_scrub = on_scrub
        self._n_faces = 0
        self._hovered_frames = 0
        self._shown = None
        self._summary_key = None
        self._limits_key = None
        with dpg.plot(label="per triangle at t", height=height, width=-1, parent=parent,
                      no_menus=True) as self.triangle_plot:
            self.tri_x = dpg.add_plot_axis(dpg.mvXAxis, label="triangle")
            self.tri_y = dpg.add_plot_axis(dpg.mvYAxis, label="")
            self.bars = dpg.add_bar_series([0.0], [0.0], weight=1.0, parent=self.tri_y, label="bars")
            self.hist = dpg.add_histogram_series([0.0], bins=HIST_BINS, parent=self.tri_y, show=False,
                                                 label="histogram")
        self.axis_radio = None
        if axis_choice is not None:
            choices, chosen = axis_choice
            with dpg.group(horizontal=True, parent=parent):
                dpg.add_text("y axis over t:")
                self.axis_radio = dpg.add_radio_button(choices, horizontal=True, default_value=choices[0],
                                                       callback=lambda s, v: chosen(v))
        with dpg.plot(label="over t: computing...", height=height, width=-1, parent=parent,
                      no_menus=True) as self.summary_plot:
            dpg.add_plot_legend(location=dpg.mvPlot_Location_North, horizontal=True, outside=True)
            self.sum_x = dpg.add_plot_axis(dpg.mvXAxis, label="t")
            self.sum_y = dpg.add_plot_axis(dpg.mvYAxis, label="")
            self.sum_y2 = dpg.add_plot_axis(dpg.mvYAxis2, label="ARAP", opposite=True, show=False)
            self.lines = {}
            for mode in ("linear", "arap"):
                for stat in ("max", "mean"):
                    item = dpg.add_line_series([0.0, 1.0], [0.0, 0.0], parent=self.sum_y, show=False,
                                               label=f"{'ARAP' if mode == 'arap' else 'linear'} {stat}")
                    dpg.bind_item_theme(item, _line_theme(SERIES_COLORS[mode, stat]))
                    self.lines[mode, stat] = item
            self.key_lines = dpg.add_inf_line_series([0.0, 1.0], parent=self.sum_y, label="keys")
            dpg.bind_item_theme(self.key_lines, _line_theme(KEY_LINE_COLOR))
            self.t_line = dpg.add_drag_line(parent=self.summary_plot, default_value=0.0, vertical=True,
                                            color=T_LINE_COLOR, thickness=2.0, callback=self._dragged,
                                            label="t")
        self._span = None
        with dpg.item_handler_registry() as handlers:
            dpg.add_item_clicked_handler(button=dpg.mvMouseButton_Left, callback=self._clicked)
        dpg.bind_item_handler_registry(self.summary_plot, handlers)

    def _dragged(self, sender, app_data=None, user_data=None):
        self._on_scrub(float(dpg.get_value(sender)))  # the state clips to the keys' span

    def _clicked(self, *args):
        self._on_scrub(float(dpg.get_plot_mouse_pos()[0]))

    @property
    def uses_bars(self):
        """bool : the per-triangle plot shows bars (else a histogram)."""
        return self._n_faces <= self.bar_budget

    @property
    def hovered_triangle(self):
        """int or None : the triangle whose bar is under the mouse.

        The plot library updates the plot mouse position while drawing the
        hovered plot, so in the first frame over this plot it still holds the
        other plot's: the position counts from the second frame on.
        """
        hovered = self.uses_bars and dpg.is_item_hovered(self.triangle_plot)
        self._hovered_frames = self._hovered_frames + 1 if hovered else 0
        if self._hovered_frames < 2:
            return None
        x = int(round(dpg.get_plot_mouse_pos()[0]))
        return x if 0 <= x < self._n_faces else None

    def points_shown(self):
        """int : times drawn in the over-t plot's curves (0 while they are hidden)."""
        item = self.lines["linear", "max"]
        return len(dpg.get_value(item)[0]) if dpg.is_item_shown(item) else 0

    def build(self, state):
        """Prepare for the state's mesh (once per loaded mesh)."""
        self._n_faces = state.n_faces
        self._x = np.arange(state.n_faces, dtype=np.float64).tolist()
        dpg.configure_item(self.bars, show=self.uses_bars)
        dpg.configure_item(self.hist, show=not self.uses_bars)
        dpg.configure_item(self.tri_x, label="triangle" if self.uses_bars else "value")
        self._shown = self._summary_key = self._limits_key = None

    def update(self, state, frame, scale):
        """Show ``frame`` of the selected measure and the current t.

        Parameters
        ----------
        state : app.state.AppState
        frame : app.state.Frame
        scale : app.colors.ColorScale
            Colour scale of the measure (its value range bounds the plots).
        """
        if dpg.get_value(self.t_line) != state.time:
            dpg.set_value(self.t_line, state.time)
        self._set_span(state.seq)
        measure = MEASURE_INFO[state.display.measure]
        low, high = scale.value_range()
        self._update_summary(state, measure, high)
        values = denoised(frame.distortion.measure(measure.name), measure.ideal, NOISE_FLOOR)
        self._set_limits(state, measure, values, low, high)
        key = (frame.t, frame.mode, id(frame.X), measure.name)
        if key == self._shown:
            return
        self._shown = key
        plotted = finite_for_plot(values, high * 1.5)
        if self.uses_bars:
            dpg.set_value(self.bars, [self._x, plotted])
        else:
            lo, hi = self._extent(values, low, high)
            dpg.configure_item(self.hist, min_range=lo, max_range=hi)
            dpg.set_value(self.hist, [plotted])

    def _set_span(self, seq):
        """The over-t plot spans the sequence, with a line at every key."""
        span = (seq.start, seq.end, seq.times)
        if span == self._span:
            return
        self._span = span
        margin = T_MARGIN * seq.duration
        dpg.set_axis_limits(self.sum_x, seq.start - margin, seq.end + margin)
        dpg.configure_item(self.sum_x, label="t" if seq.times == (0.0, 1.0) else "t (s)")
        dpg.set_value(self.key_lines, [list(seq.times)])

    @staticmethod
    def _extent(values, low, high):
        """Axis range holding the frame's finite values (negative area ratios included) and the scale."""
        finite = values[np.isfinite(values)]
        lo = min(0.0, low, float(finite.min()) if len(finite) else 0.0)
        hi = max(high, float(finite.max()) if len(finite) else high)
        pad = 0.05 * max(hi - lo, 1e-9)
        return lo - (pad if lo < 0 else 0.0), hi + pad

    def _set_limits(self, state, measure, values, low, high):
        lo, hi = self._extent(values, low, high)
        key = (measure.name, lo, hi, self._n_faces)
        if key == self._limits_key:
            return
        self._limits_key = key
        dpg.configure_item(self.tri_y, label=measure.label if self.uses_bars else "triangles")
        dpg.configure_item(self.triangle_plot, label=f"{measure.title} at t")  # (its x axis: per triangle)
        if self.uses_bars:
            dpg.set_axis_limits(self.tri_y, lo, hi)
            dpg.set_axis_limits(self.tri_x, -1.0, float(self._n_faces))
        else:
            dpg.set_axis_limits_auto(self.tri_y)
            dpg.set_axis_limits(self.tri_x, lo, hi)
            dpg.fit_axis_data(self.tri_y)

    def _update_summary(self, state, measure, high):
        progress = state.summary_progress()
        axis_mode = state.display.plot_axis
        key = (id(progress), measure.name, axis_mode)
        if key == self._summary_key:
            return
        self._summary_key = key
        log = axis_mode == "log"
        per_method = axis_mode == "per method"
        for axis in (self.sum_y, self.sum_y2):
            dpg.configure_item(axis, scale=dpg.mvPlotScale_Log10 if log else dpg.mvPlotScale_Linear)
        dpg.configure_item(self.sum_y, label=f"{measure.label} (linear)" if per_method else measure.label)
        dpg.configure_item(self.sum_y2, show=per_method, label=f"{measure.label} (ARAP)")
        for item in self.lines.values():  # no curve until there is one: a flat 0 would read as no distortion
            dpg.configure_item(item, show=progress is not None)
        if progress is None:
            dpg.configure_item(self.summary_plot, label=f"{measure.label} over t: computing...")
            return
        floor = NOISE_FLOOR if log else 0.0
        tops = {}
        for (mode, stat), item in self.lines.items():
            s = progress.summaries[mode]
            series = denoised((s.max if stat == "max" else s.mean)[measure.name], measure.ideal, NOISE_FLOOR)
            if log:  # the ideal 0 of deviation has no log: it sits on the noise floor
                series = np.maximum(series, floor)
            self._move(item, self.sum_y2 if per_method and mode == "arap" else self.sum_y)
            dpg.set_value(item, [s.t.tolist(), finite_for_plot(series, high * 1.5)])
            finite = series[np.isfinite(series)]
            tops[mode] = max(tops.get(mode, 0.0), float(finite.max()) if len(finite) else 0.0)
        state_text = f"noise floor {NOISE_FLOOR:g}" if progress.complete else \
            f"computing {progress.done}/{progress.total}"
        dpg.configure_item(self.summary_plot, label=f"{measure.label} over t ({state_text})")
        self._fit_y(self.sum_y, tops.get("linear", 0.0) if per_method else max(tops.values()), measure, log)
        if per_method:
            self._fit_y(self.sum_y2, tops.get("arap", 0.0), measure, log)

    @staticmethod
    def _move(item, axis):
        """Put a series on ``axis`` (moved, never re-created: Dear PyGui's configure_item cannot change a parent)."""
        if dpg.get_item_parent(item) != axis:
            dpg.move_item(item, parent=axis)

    def snapshot(self):
        """dict : what tests read: Dear PyGui's item count (constant as methods and measures change), the y axis
        (1 or 2) each over-t series is on, and the window-pixel box of the y-axis choices (None if hidden)."""
        axes = {self.sum_y: 1, self.sum_y2: 2}
        radio = self.axis_radio
        box = None
        if radio is not None and dpg.is_item_visible(radio):
            (x, y), (w, h) = dpg.get_item_rect_min(radio), dpg.get_item_rect_size(radio)
            box = [x, y, x + w, y + h]
        return {"items": len(dpg.get_all_items()), "axis_radio": box,
                "series_axes": {f"{mode} {stat}": axes.get(dpg.get_item_parent(item))
                                for (mode, stat), item in self.lines.items()}}

    @staticmethod
    def _fit_y(axis, top, measure, log):
        """Y range from the ideal (or the noise floor on a log axis) to a little above ``top``."""
        bottom = NOISE_FLOOR if log else min(measure.ideal, 0.0)
        if log:
            top = max(top, 10 * NOISE_FLOOR)
            dpg.set_axis_limits(axis, bottom, top * 2.0)
        else:
            span = max(top - bottom, NOISE_FLOOR * 10)
            dpg.set_axis_limits(axis, bottom, bottom + 1.08 * span)
