"""The malformed-input corpus of ``tests/corpus``: what reading each file must give.

:data:`EXPECTED` lists every corpus file with what reading it must give:
:data:`LOADS` or the exact :mod:`shapeinterp.core.errors` class, the 1-based
line the error names (None for a problem with the whole file) and words the
message must contain, so that it says what was expected. ``mesh_*`` files
are read with ``core.read_mesh``; ``pose_*`` files with ``core.read_pose``
against ``mesh_good.obj`` (a unit square of 5 vertices and 4 triangles).
:data:`CONTENT` holds what the files that load must give.

:data:`LIMITED` lists the files of ``tests/corpus/limits``: each is refused
only under the small limits of :mod:`core.textio` the table gives (so that
the files stay small), e.g. a line just over ``MAX_LINE_BYTES = 4096``;
under the real limits each loads or is refused for another reason.
"""

from __future__ import annotations

from shapeinterp.core import (
    BinaryFileError,
    DegenerateTriangleError,
    EmptyFileError,
    FaceIndexError,
    FaceMismatchError,
    LimitError,
    ParseError,
    VertexCountError,
)

from .paths import CORPUS

__all__ = ["CORPUS", "LIMITS_DIR", "LOADS", "EXPECTED", "CONTENT", "LIMITED"]

#: The files refused under small limits (see :data:`LIMITED`).
LIMITS_DIR = CORPUS / "limits"

#: The result of a file that must load.
LOADS = "loads"

#: file -> (expected result, line, words in the message)
EXPECTED = {
    # --- meshes: odd but valid ---------------------------------------------------------
    "mesh_good.obj": (LOADS, None, ""),
    "mesh_bom.obj": (LOADS, None, ""),
    "mesh_crlf.obj": (LOADS, None, ""),
    "mesh_cr_only.obj": (LOADS, None, ""),
    "mesh_tabs.obj": (LOADS, None, ""),
    "mesh_no_final_newline.obj": (LOADS, None, ""),
    "mesh_indented_comments.obj": (LOADS, None, ""),
    "mesh_mixed_polygons.obj": (LOADS, None, ""),
    "mesh_negative_indices.obj": (LOADS, None, ""),
    "mesh_slashes.obj": (LOADS, None, ""),
    "mesh_other_keywords.obj": (LOADS, None, ""),
    "mesh_xyzw_colors.obj": (LOADS, None, ""),
    # --- meshes: refused -----------------------------------------------------------------
    "mesh_empty.obj": (EmptyFileError, None, "file is empty"),
    "mesh_blank.obj": (EmptyFileError, None, "file is empty"),
    "mesh_only_comments.obj": (EmptyFileError, None, "no vertices: expected 'v x y [z]' lines"),
    "mesh_only_faces.obj": (EmptyFileError, None, "no vertices: expected 'v x y [z]' lines"),
    "mesh_keyframe_given_as_mesh.obj": (EmptyFileError, None, "no vertices: expected 'v x y [z]'"),
    "mesh_no_faces.obj": (EmptyFileError, None, "no faces: expected 'f' lines"),
    "mesh_binary_garbage.obj": (BinaryFileError, 3, "byte 0x89 is not valid UTF-8"),
    "mesh_nul_byte.obj": (BinaryFileError, 3, "byte 0x00 (NUL): the file is binary, expected text"),
    "mesh_utf16.obj": (BinaryFileError, 1, "UTF-16"),
    "mesh_latin1.obj": (BinaryFileError, 3, "byte 0xe9 is not valid UTF-8"),
    "mesh_truncated_vertex.obj": (ParseError, 10, "only 1 coordinate, expected at least 2"),
    "mesh_vertex_one_coord.obj": (ParseError, 2, "only 1 coordinate, expected at least 2"),
    "mesh_vertex_bare.obj": (ParseError, 3, "no coordinates, expected at least 2"),
    "mesh_letters_in_number.obj": (ParseError, 3, "expected a number for the y coordinate, found 'abc'"),
    "mesh_number_with_suffix.obj": (ParseError, 3, "expected a number for the y coordinate, found '1.0f'"),
    "mesh_comma_decimal.obj": (ParseError, 2, "expected a number for the x coordinate, found '1,5'"),
    "mesh_nan.obj": (ParseError, 3, "non-finite coordinate (nan, 1.0, 0.0), expected finite"),
    "mesh_inf.obj": (ParseError, 4, "non-finite coordinate (1.0, -inf, 0.0), expected finite"),
    "mesh_overflow_float.obj": (ParseError, 2, "non-finite coordinate (inf, 0.0, 0.0), expected finite"),
    "mesh_mixed_columns_nan_w.obj": (ParseError, 4, "vertex 3 has a non-finite coordinate (1.0, 1.0, 0.0, nan), "
                                     "expected finite numbers"),
    "mesh_colour_inf.obj": (ParseError, 5, "vertex 4 has a non-finite coordinate (0.0, 1.0, 0.0, 1.0, 1.0, inf), "
                            "expected finite numbers"),
    "mesh_huge_coordinate.obj": (ParseError, 2, "vertex 2 has a coordinate beyond +-1e+150 (1e+200, 0.0, 0.0), "
                                 "expected finite numbers of magnitude at most 1e+150"),
    "mesh_index_zero.obj": (FaceIndexError, 7, "corner 1 has vertex index 0, expected 1..5"),
    "mesh_index_past_end.obj": (FaceIndexError, 10, "refers to vertex 6, but the file has 5 vertices (expected 1..5)"),
    "mesh_index_out_of_range.obj": (FaceIndexError, 7, "refers to vertex 50, but the file has 5 vertices"),
    "mesh_index_huge.obj": (FaceIndexError, 6, "refers to vertex 99999999999999999999999, beyond the limit"),
    "mesh_negative_out_of_range.obj": (FaceIndexError, 6, "relative index -6, but only 5 vertices precede this "
                                       "line (expected -1..-5)"),
    "mesh_negative_before_vertices.obj": (FaceIndexError, 1, "relative index -1, but only 0 vertices precede"),
    "mesh_face_two_corners.obj": (FaceIndexError, 7, "face has 2 corners, expected at least 3"),
    "mesh_face_no_corners.obj": (FaceIndexError, 7, "face has 0 corners, expected at least 3"),
    "mesh_face_comment_only.obj": (FaceIndexError, 7, "face has 0 corners, expected at least 3"),
    "mesh_face_text_corner.obj": (ParseError, 6, "expected an integer vertex index for corner 2"),
    "mesh_face_float_index.obj": (ParseError, 6, "expected an integer vertex index for corner 2 "
                                  "('f a b c' or 'f a/t/n ...'), found '2.0'"),
    "mesh_face_slash_first.obj": (ParseError, 6, "expected an integer vertex index for corner 1"),
    "mesh_face_slash_in_middle.obj": (ParseError, 7, "corner 3 ('f a b c' or 'f a/t/n ...'), found '/3'"),
    "mesh_face_continuation.obj": (ParseError, 6, "line continuations are not supported"),
    "mesh_degenerate_triangle.obj": (DegenerateTriangleError, 6, "triangle 2 (vertices 1, 2, 3) has zero area"),
    "mesh_repeated_corner.obj": (DegenerateTriangleError, 7, "(vertices 2, 2, 3) has zero area"),
    "mesh_duplicate_vertex.obj": (DegenerateTriangleError, 7, "(vertices 2, 3, 4) has zero area"),
    # --- poses for mesh_good.obj: odd but valid --------------------------------------------
    "pose_good.txt": (LOADS, None, ""),
    "pose_xyz.txt": (LOADS, None, ""),
    "pose_comments_blank_lines.txt": (LOADS, None, ""),
    "pose_bom_crlf.txt": (LOADS, None, ""),
    "pose_tabs.txt": (LOADS, None, ""),
    "pose_no_final_newline.txt": (LOADS, None, ""),
    "pose_inverted.txt": (LOADS, None, ""),
    "pose_obj_vertices_only.obj": (LOADS, None, ""),
    "pose_obj_same_faces.obj": (LOADS, None, ""),
    "pose_obj_bom_named_txt.txt": (LOADS, None, ""),
    # --- poses: refused ------------------------------------------------------------------------
    "pose_empty.txt": (EmptyFileError, None, "file is empty"),
    "pose_only_comments.txt": (EmptyFileError, None, "no positions: expected lines 'x y'"),
    "pose_binary.txt": (BinaryFileError, 1, "byte 0x00 (NUL): the file is binary"),
    "pose_one_too_few.txt": (VertexCountError, 4, "pose has 4 vertices but the mesh mesh_good.obj has 5: "
                             "expected one 'x y' line per mesh vertex"),
    "pose_one_too_many.txt": (VertexCountError, 7, "pose has 6 vertices but the mesh mesh_good.obj has 5: "
                              "expected one 'x y' line per mesh vertex; vertex 6 on this line is one too many"),
    "pose_other_mesh.txt": (VertexCountError, 6, "12 vertices but the mesh mesh_good.obj has 5: expected one "
                            "'x y' line per mesh vertex; vertex 6 on this line is the first of 7 extra"),
    "pose_obj_too_few.obj": (VertexCountError, 4, "pose has 4 vertices but the mesh mesh_good.obj has 5"),
    "pose_letters.txt": (ParseError, 3, "expected a number for the y coordinate, found 'one'"),
    "pose_one_value.txt": (ParseError, 3, "expected 2 numbers 'x y' (or 3, 'x y z'), found 1 value: '1'"),
    "pose_four_values.txt": (ParseError, 3, "expected 2 numbers 'x y' (or 3, 'x y z'), found 4 values"),
    "pose_truncated.txt": (ParseError, 5, "expected 2 numbers 'x y' (or 3, 'x y z'), found 1 value: '0.'"),
    "pose_nan.txt": (ParseError, 4, "expected finite numbers 'x y' of magnitude at most 1e+150, found 'nan 1' "
                     "(a non-finite coordinate)"),
    "pose_inf.txt": (ParseError, 5, "found '0.5 1e999' (a non-finite coordinate)"),
    "pose_huge_coordinate.txt": (ParseError, 4, "found '-3e160 1' (a coordinate beyond +-1e+150)"),
    "pose_mixed_columns_nan_z.txt": (ParseError, 2, "expected finite numbers 'x y' of magnitude at most 1e+150, "
                                     "found '1.1 0.1 nan' (a non-finite coordinate)"),
    "pose_mixed_columns_huge_z.txt": (ParseError, 4, "found '1 1 -2e200' (a coordinate beyond +-1e+150)"),
    "pose_obj_other_faces.obj": (FaceMismatchError, 9, "triangle 4 is 1 4 5 here but 4 1 5 in the mesh"),
    "pose_obj_fewer_faces.obj": (FaceMismatchError, 7, "(2 vs 4 triangles; the pose ends after triangle 2); "
                                 "expected the same faces"),
    "pose_obj_bad_index.obj": (FaceIndexError, 6, "refers to vertex 6, but the file has 5 vertices"),
}

SQUARE_V = [[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5]]
SQUARE_F = [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]]
POSE = [[0, 0], [1.1, 0.1], [1.0, 1.2], [-0.1, 1.0], [0.5, 0.6]]

#: what the odd-but-valid files must give: (vertices, faces) or pose positions
CONTENT = {
    **{name: (SQUARE_V, SQUARE_F) for name in (
        "mesh_good.obj", "mesh_bom.obj", "mesh_crlf.obj", "mesh_cr_only.obj", "mesh_tabs.obj",
        "mesh_no_final_newline.obj", "mesh_indented_comments.obj", "mesh_other_keywords.obj")},
    "mesh_mixed_polygons.obj": (
        [[0, 0], [1, 0], [2, 0], [2, 1], [1, 1], [0, 1], [1, 2], [0.5, 2.5]],
        [[0, 1, 4], [0, 4, 5], [1, 2, 3], [1, 3, 4], [5, 4, 6], [5, 6, 7]],
    ),
    "mesh_negative_indices.obj": ([[0, 0], [1, 0], [1, 1], [0, 1]], [[0, 1, 2], [0, 2, 3]]),
    "mesh_slashes.obj": ([[0, 0], [1, 0], [1, 1], [0, 1]], [[0, 1, 2], [0, 2, 3], [1, 2, 3]]),
    "mesh_xyzw_colors.obj": ([[0, 0], [1, 0], [1, 1], [0, 1]], [[0, 1, 2], [0, 2, 3]]),
    **{name: POSE for name in ("pose_good.txt", "pose_bom_crlf.txt", "pose_no_final_newline.txt")},
    **{name: SQUARE_V for name in ("pose_xyz.txt", "pose_comments_blank_lines.txt", "pose_tabs.txt")},
    "pose_inverted.txt": [[0, 0], [1, 0], [1, 1], [0, 1], [1.5, 1.5]],
    **{name: SQUARE_V[:4] + [[0.5, 0.6]] for name in (
        "pose_obj_vertices_only.obj", "pose_obj_same_faces.obj", "pose_obj_bom_named_txt.txt")},
}

_LINE = {"MAX_LINE_BYTES": 4096}
_LONG = "(MAX_LINE_BYTES); expected one vertex, face or position per line; refused before reading its values"

#: file of ``tests/corpus/limits`` -> (limits set in core.textio, error class, line, exact message after ``path:``)
LIMITED = {
    "mesh_long_v_line.obj": (_LINE, LimitError, 7,
                             f"line is 4,097 bytes long, more than the limit of 4,096 bytes {_LONG}"),
    "mesh_long_f_line.obj": (_LINE, LimitError, 302,
                             f"line is 5,893 bytes long, more than the limit of 4,096 bytes {_LONG}"),
    "pose_long_line.txt": (_LINE, LimitError, 4,
                           f"line is 4,104 bytes long, more than the limit of 4,096 bytes {_LONG}"),
    "mesh_indented_too_many_vertices.obj": (
        {"MAX_VERTICES": 4}, LimitError, None,
        "5 'v' lines, more than the limit of 4 vertices; refused before reading the numbers"),
    "mesh_indented_too_many_faces.obj": (
        {"MAX_FACES": 3}, LimitError, None,
        "4 'f' lines, more than the limit of 3 triangles; refused before reading the numbers"),
    "pose_indented_too_many_lines.txt": (
        {"MAX_VERTICES": 5}, LimitError, None,
        "6 positions, more than the limit of 5; refused before reading the numbers"),
}
