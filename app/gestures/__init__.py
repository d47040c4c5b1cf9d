"""The canvas's and the timeline's gestures, without a window.

Small controllers that take plain canvas events (a press, the pointer
moving, a release, a wheel step; positions in canvas pixels with y down)
and a view transform, and act through the public methods of
:class:`app.state.AppState` and :class:`app.posing.PoseEditor`:

- :mod:`.canvas`: which gesture a press starts (:class:`CanvasGestures`), a click or a pan;
- :mod:`.pose`: Pose mode's pin drag and rigid-region box or lasso;
- :mod:`.panzoom`: wheel zoom, pan, fit;
- :mod:`.timeline`: key markers and the over-t plot's click and drag;
- :mod:`.hover`: the triangle under the pointer;
- :mod:`.transform`: the world-to-canvas transform they share with the canvas.

Nothing here imports a GUI toolkit; ``app/gui/`` translates Dear PyGui's
input into these calls and draws the result.
"""

from .canvas import CanvasGestures, ClickOrPan
from .events import BUTTONS, LEFT, MIDDLE, NO_MODIFIERS, RIGHT, Modifiers
from .hover import HoverTarget, hover_at
from .panzoom import PanZoom
from .pose import PinDrag, RegionSelect
from .timeline import KeyStripGestures, StripAxis, TimeScrub
from .transform import CanvasTransform, focus_box

__all__ = ["CanvasGestures", "ClickOrPan", "BUTTONS", "LEFT", "MIDDLE", "RIGHT", "NO_MODIFIERS", "Modifiers",
           "HoverTarget", "hover_at", "PanZoom", "PinDrag", "RegionSelect", "KeyStripGestures", "StripAxis",
           "TimeScrub", "CanvasTransform", "focus_box"]
