"""The Dear PyGui window: a thin view over :class:`shapeinterp.app.state.AppState`.

Only the modules of this package import Dear PyGui, and this file imports
none of them, so ``shapeinterp.app.gui.canvas_math`` (screen transforms and
color tables, no toolkit) can be used without a display.
"""
