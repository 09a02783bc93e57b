"""vibroBed tests: sources can be read more than once, and know whether the window was given.

License: GPL-3.0-or-later
"""

import numpy as np

from vtk_cases import write_vtkwrite_series
from vibrobed.sources import SourceOptions, open_source


def test_a_source_reads_its_frames_again_on_every_pass(tmp_path):
    case = tmp_path / "case"
    write_vtkwrite_series(case, [0.0, 0.1, 0.2])
    source = open_source(case, SourceOptions(pixel_size=0.01))
    first = [(f.time, f.data.copy()) for f in source]
    second = [(f.time, f.data) for f in source]
    assert [t for t, _ in first] == [t for t, _ in second] == [0.0, 0.1, 0.2]
    assert all(np.array_equal(a, b, equal_nan=True) for (_, a), (_, b) in zip(first, second))
    assert not source.window_given
    given = open_source(case, SourceOptions(pixel_size=0.01, window=(0.0, 0.1, 0.0, 0.1)))
    assert given.window_given and given.grid.shape == (10, 10)
