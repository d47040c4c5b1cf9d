"""The parts of shapeinterp around the core: the command line (:mod:`.cli`),
loading (:mod:`.loading`), rendering (:mod:`.render`) and export
(:mod:`.export`), the app's state without a GUI toolkit (:mod:`.state`),
and the Dear PyGui window in :mod:`.gui`. Nothing outside ``gui`` imports
Dear PyGui.
"""
