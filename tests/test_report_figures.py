"""How the report picks and frames Fig. 5's snapshots (``report.frames_around``, ``report.vertical_stretch``)."""
import pytest

from uprush import report


def _entries(step, end=1.0):
    return [(round(k * step, 10), f"p{k}.vtu") for k in range(int(round(end / step)) + 1)]


def test_frames_around_the_breaking_are_the_nearest_snapshots_in_order():
    """Snapshots every 0.1 s, breaking at 0.52 s: the ones nearest 0.32 .. 0.82 s."""
    picked = report.frames_around(_entries(0.1), 0.52, 0.1)
    assert [t for t, _ in picked] == pytest.approx([0.3, 0.4, 0.5, 0.6, 0.7, 0.8])


def test_frames_around_skip_times_without_a_snapshot():
    """Past the run's last snapshot (1.0 s) no frame is made up, and a sparse run gives only the snapshot within
    half an interval of the breaking, once."""
    assert [t for t, _ in report.frames_around(_entries(0.1), 0.93, 0.1)] == pytest.approx([0.7, 0.8, 0.9, 1.0])
    assert [t for t, _ in report.frames_around(_entries(0.5), 0.52, 0.1)] == [0.5]


def test_vertical_stretch_keeps_equal_aspect_unless_the_panel_is_a_line():
    """A 20 deg tank (3 m by 1.5 m) is drawn at equal aspect; a 5 deg one (15.8 m by 1.4 m) with its heights
    stretched so that the panel is FIG5_MAX_ELONGATION times longer than high."""
    assert report.vertical_stretch(3.0, 1.5) == 1.0
    s = report.vertical_stretch(15.8, 1.4)
    assert s == pytest.approx(15.8 / 1.4 / report.FIG5_MAX_ELONGATION)
    assert 15.8 / (1.4 * s) == pytest.approx(report.FIG5_MAX_ELONGATION)
