"""Distortion plots: the selected measure per triangle now, and its max / mean over t.

The per-triangle plot is a bar series by triangle index for meshes up to
``bar_budget`` triangles and a histogram above. The summary plot shows the
maximum and mean over t of linear and ARAP together, with a vertical line
at the current t that can be dragged to scrub.
"""

from __future__ import annotations

import numpy as np

import dearpygui.dearpygui as dpg

from ...core import MEASURE_INFO

__all__ = ["DistortionPlots", "BAR_BUDGET", "finite_for_plot"]

#: Largest mesh shown as one bar per triangle.
BAR_BUDGET = 5_000
HIST_BINS = 40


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


class DistortionPlots:
    """Two plots of the selected distortion measure.

    Parameters
    ----------
    parent : int or str
        Container.
    height : int
        Height of each plot in pixels.
    on_scrub : callable
        Called with a new t when the time line in the summary plot is dragged.
    bar_budget : int
        Meshes with more triangles get a histogram.
    """

    def __init__(self, parent, height, on_scrub, bar_budget=BAR_BUDGET):
        self.bar_budget = int(bar_budget)
        self._on_scrub = on_scrub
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
        with dpg.plot(label="over t: computing...", height=height, width=-1, parent=parent,
                      no_menus=True) as self.summary_plot:
            dpg.add_plot_legend(location=dpg.mvPlot_Location_North, horizontal=True, outside=True)
            self.sum_x = dpg.add_plot_axis(dpg.mvXAxis, label="t")
            self.sum_y = dpg.add_plot_axis(dpg.mvYAxis, label="")
            self.lines = {
                (mode, stat): dpg.add_line_series([0.0, 1.0], [0.0, 0.0], parent=self.sum_y,
                                                  label=f"{'ARAP' if mode == 'arap' else 'linear'} {stat}")
                for mode in ("linear", "arap") for stat in ("max", "mean")
            }
            self.t_line = dpg.add_drag_line(parent=self.summary_plot, default_value=0.0, vertical=True,
                                            color=(230, 40, 40, 255), thickness=1.5, callback=self._dragged)
        dpg.set_axis_limits(self.sum_x, 0.0, 1.0)

    def _dragged(self, sender, app_data=None, user_data=None):
        self._on_scrub(float(dpg.get_value(sender)))

    @property
    def uses_bars(self):
        """bool : the per-triangle plot shows bars (else a histogram)."""
        return self._n_faces <= self.bar_budget

    def build(self, state):
        """Prepare for the state's mesh (once per loaded mesh)."""
        self._n_faces = state.n_faces
        self._x = np.arange(state.n_faces, dtype=np.float64).tolist()
        dpg.configure_item(self.bars, show=self.uses_bars)
        dpg.configure_item(self.hist, show=not self.uses_bars)
        dpg.configure_item(self.tri_x, label="triangle" if self.uses_bars else "value")
        self._shown = self._summary_key = self._limits_key = None

    def update(self, state, frame, low, high):
        """Show ``frame`` of the selected measure and the current t.

        Parameters
        ----------
        state : app.state.AppState
        frame : app.state.Frame
        low, high : float
            Color scale of the measure (the plots' value range).
        """
        if dpg.get_value(self.t_line) != state.playback.t:
            dpg.set_value(self.t_line, state.playback.t)
        self._update_summary(state, high)
        self._set_limits(state, low, high)
        key = (frame.t, frame.mode, id(frame.X), state.display.measure)
        if key == self._shown:
            return
        self._shown = key
        values = finite_for_plot(frame.distortion.measure(state.display.measure), high * 1.5)
        if self.uses_bars:
            dpg.set_value(self.bars, [self._x, values])
        else:
            peak = self._mode_peak(state, high)
            dpg.configure_item(self.hist, min_range=min(low, 0.0), max_range=peak * 1.1)
            dpg.set_value(self.hist, [values])

    def _set_limits(self, state, low, high):
        key = (state.display.measure, low, high, self._n_faces, state.mode, state.summaries() is not None)
        if key == self._limits_key:
            return
        self._limits_key = key
        dpg.configure_item(self.tri_y, label=MEASURE_INFO[state.display.measure].label if self.uses_bars else "triangles")
        dpg.configure_item(self.triangle_plot, label=f"{MEASURE_INFO[state.display.measure].title} per triangle at t")
        if self.uses_bars:
            dpg.set_axis_limits(self.tri_y, min(0.0, low), self._mode_peak(state, high) * 1.1)
            dpg.set_axis_limits(self.tri_x, -1.0, float(self._n_faces))
        else:
            dpg.set_axis_limits_auto(self.tri_y)
            dpg.set_axis_limits(self.tri_x, min(low, 0.0), self._mode_peak(state, high) * 1.1)
            dpg.fit_axis_data(self.tri_y)

    @staticmethod
    def _mode_peak(state, high):
        """Largest finite value of the measure over t in the current mode (else ``high``)."""
        summaries = state.summaries()
        if summaries is None:
            return high
        peaks = np.asarray(summaries[state.mode].max[state.display.measure], dtype=np.float64)
        peaks = peaks[np.isfinite(peaks)]
        return float(min(peaks.max(), high)) if len(peaks) and peaks.max() > 0 else high

    def _update_summary(self, state, high):
        summaries = state.summaries()
        key = (id(summaries), state.display.measure)
        if key == self._summary_key:
            return
        self._summary_key = key
        label = MEASURE_INFO[state.display.measure].label
        dpg.configure_item(self.sum_y, label=label)
        for item in self.lines.values():  # no curve until there is one: a flat 0 would read as no distortion
            dpg.configure_item(item, show=summaries is not None)
        if summaries is None:
            dpg.configure_item(self.summary_plot, label=f"{label} over t: computing...")
            return
        for (mode, stat), item in self.lines.items():
            s = summaries[mode]
            series = s.max if stat == "max" else s.mean
            dpg.set_value(item, [s.t.tolist(), finite_for_plot(series[state.display.measure], high * 1.5)])
        dpg.configure_item(self.summary_plot, label=f"{label} over t: max and mean")
        dpg.fit_axis_data(self.sum_y)
