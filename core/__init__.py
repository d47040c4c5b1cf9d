"""shapeinterp core: 2D triangle-mesh shape interpolation.

Mesh and pose I/O with clear errors (readers and writers, OBJ texture
coordinates and their image), linear and as-rigid-as-possible
interpolators (factor once, solve per frame), ARAP posing by handles
(``ARAPDeformer``), the anchor, per-triangle distortion, and meshes made
from drawings (``mesh_drawing``; needs the optional ``mesh`` extra). No GUI
code lives here.

>>> from shapeinterp.core import read_mesh, read_pose, ARAPInterpolator   # doctest: +SKIP
>>> mesh = read_mesh("man.obj")                                          # doctest: +SKIP
>>> Q = read_pose("keyframe.txt", mesh)                                  # doctest: +SKIP
>>> X = ARAPInterpolator(mesh.vertices, Q, mesh.faces).at(0.5)           # doctest: +SKIP
"""

from .anchor import default_anchor, format_anchor, parse_anchor, resolve_anchor
from .deform import ARAPDeformer, DeformResult, arap_deform
from .drawing import DrawingMesher, mesh_drawing
from .distortion import MEASURE_INFO, MEASURES, Distortion, DistortionSummary, Measure, measure_info
from .errors import (
    AnchorError,
    ArgumentError,
    ArrayError,
    OptionError,
    BinaryFileError,
    ConditionWarning,
    DegenerateTriangleError,
    EmptyFileError,
    FaceIndexError,
    FaceMismatchError,
    InputError,
    InputWarning,
    LimitError,
    MirrorWarning,
    MIRROR_OPTION_WORDS,
    ParseError,
    ShapeInterpError,
    VertexCountError,
    display_path,
)
from .easing import EASINGS, Easing, ease, parse_easing
from .frames import read_frames, write_frames
from .ideal import IdealMaps
from .interpolate import METHOD_LABELS, METHODS, WEIGHTS, ARAPInterpolator, LinearInterpolator, interpolate_frame
from .keyframes import INTERPOLATIONS, STRETCHES, KeyframeInterpolator, PiecewiseSequence, SmoothSequence
from .mesh import MAX_COORDINATE, Mesh
from .mtl import format_mtl
from .obj import ObjFrames, format_obj, parse_obj, read_mesh, write_mesh, write_obj
from .optional import MissingDependencyError
from .outline import EmptyDrawingError
from .protocol import Interpolator
from .pose import MIRROR_CHOICES, Pose, format_pose, load_pose, parse_keyframe, read_pose, write_pose
from .scene import LoadedScene, Scene, SceneError, SceneKey, format_scene, load_scene, read_scene, scene_of, write_scene

__all__ = [
    "read_mesh", "write_mesh", "parse_obj", "format_obj", "write_obj", "ObjFrames", "read_frames", "write_frames",
    "format_mtl",
    "mesh_drawing", "DrawingMesher", "EmptyDrawingError", "MissingDependencyError",
    "read_pose", "load_pose", "parse_keyframe", "format_pose", "write_pose", "Mesh", "Pose",
    "ARAPDeformer", "DeformResult", "arap_deform",
    "LinearInterpolator", "ARAPInterpolator", "IdealMaps", "interpolate_frame", "METHODS", "METHOD_LABELS", "WEIGHTS",
    "parse_anchor", "format_anchor", "default_anchor", "resolve_anchor",
    "Distortion", "DistortionSummary", "Measure", "MEASURE_INFO", "MEASURES", "measure_info", "MIRROR_CHOICES",
    "ShapeInterpError", "InputError", "ParseError", "EmptyFileError", "BinaryFileError",
    "FaceIndexError", "DegenerateTriangleError", "VertexCountError", "FaceMismatchError",
    "LimitError", "ArgumentError", "ArrayError", "OptionError", "AnchorError", "InputWarning", "MirrorWarning", "MIRROR_OPTION_WORDS",
    "ConditionWarning", "MAX_COORDINATE",
    "display_path",
    "KeyframeInterpolator", "PiecewiseSequence", "SmoothSequence", "Interpolator", "INTERPOLATIONS", "STRETCHES", "EASINGS", "Easing", "ease", "parse_easing",
    "Scene", "SceneKey", "LoadedScene", "SceneError", "read_scene", "write_scene", "format_scene", "load_scene",
    "scene_of",
]
