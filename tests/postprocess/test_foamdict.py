"""vibroBed tests: the minimal OpenFOAM dictionary reader (frameMotionProperties).

License: GPL-3.0-or-later
"""

import pytest

from vtk_cases import write_frame_motion
from vibrobed.errors import VibrobedError
from vibrobed.foamdict import frame_motion_frequency, frame_motion_start, parse_foam_dictionary


def test_nested_entries_comments_and_lists():
    text = """
    /* header */ FoamFile { version 2.0; object frameMotionProperties; }
    frameMotion sinusoidal; // the model
    sinusoidalCoeffs { amplitude 4.5e-3; frequency [0 0 -1 0 0] 7.5; direction (0 1 0); }
    tableCoeffs { file "<constant>/shaker.dat"; }
    """
    entries = parse_foam_dictionary(text)
    assert entries["frameMotion"] == "sinusoidal"
    assert entries["sinusoidalCoeffs"]["direction"] == "(0 1 0)"
    assert entries["tableCoeffs"]["file"] == '"<constant>/shaker.dat"'
    with pytest.raises(VibrobedError, match="missing"):
        parse_foam_dictionary("a { b 1;")


def test_frequency_from_case(tmp_path):
    assert frame_motion_frequency(tmp_path) is None  # no file: no motion
    write_frame_motion(tmp_path, 6.25)
    assert frame_motion_frequency(tmp_path) == 6.25
    (tmp_path / "constant" / "frameMotionProperties").write_text("frameMotion table; tableCoeffs { file x; }")
    assert frame_motion_frequency(tmp_path) is None
    (tmp_path / "constant" / "frameMotionProperties").write_text("frameMotion sinusoidal; sinusoidalCoeffs { }")
    with pytest.raises(VibrobedError, match="no 'frequency'"):
        frame_motion_frequency(tmp_path)


def test_motion_start_from_start_time_and_ramp(tmp_path):
    assert frame_motion_start(tmp_path) == 0.0
    (tmp_path / "constant").mkdir()
    (tmp_path / "constant" / "frameMotionProperties").write_text(
        "frameMotion sinusoidal; sinusoidalCoeffs { frequency 5; startTime 0.5; rampPeriods 3; }")
    assert frame_motion_start(tmp_path) == pytest.approx(0.5 + 3 / 5)
