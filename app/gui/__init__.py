"""The Dear PyGui window: a thin view over :class:`shapeinterp.app.state.AppState`.

Only the modules of this package import Dear PyGui, and this file imports
none of them, so ``shapeinterp.app.gui.canvas_math`` (color tables,
outlines, layout, no toolkit) can be used without a display. The modules
here bind widgets and draw; what the mouse does on the canvas and the
timeline is decided by the controllers of :mod:`shapeinterp.app.gestures`.
"""
