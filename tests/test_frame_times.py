"""``frame_times`` of a sequence: which argument it needs, said by name."""

from __future__ import annotations

import numpy as np
import pytest

from shapeinterp.core import KeyframeInterpolator, OptionError

P = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
F = np.array([[0, 1, 2]])


def _sequence():
    return KeyframeInterpolator(P, F, [(0.0, P), (1.0, P + 1.0)], method="linear")


def test_without_frames_or_fps_the_message_says_to_give_one():
    with pytest.raises(OptionError) as caught:
        _sequence().frame_times()
    message = str(caught.value)
    assert message.startswith("frame_times needs frames or fps; got neither")
    assert "frames (an integer >= 2" in message and "fps (a finite number > 0)" in message
    assert "None" not in message, "the user gave no None: the message names what to give"


def test_either_one_is_enough():
    seq = _sequence()
    assert seq.frame_times(frames=3).tolist() == [0.0, 0.5, 1.0]
    assert seq.frame_times(fps=4).tolist() == [0.0, 0.25, 0.5, 0.75, 1.0]
