"""How the report picks and frames Fig. 5's snapshots (``report.frames_around``, ``report.vertical_stretch``)."""
import pytest

from uprush import report


def _entries(step, end=1.0):
    return [(round(k * step, 10), f"p{k}.vtu") for k in range(int(round(end / step)) + 1)]


def test_frames_around_the_breaking_are_the_nearest_snapshots_in_order():
    """Snapshots every 0.1 s, breaking at 0.52 s: the ones nearest 0.32 .. 0.82 s."""
    picked = report.frames_around(_entries(0.1), 0.52, 0.1)
    assert [t for t, _ in picked] == pytest.approx([0.3, 0.4, 0.5, 0.6, 0.7, 0.8])


def test_frames_around_a_breaking_halfway_between_snapshots_are_consecutive():
    """t_break on a midpoint (0.45 s) takes one of its two neighbours as the nearest and the snapshots next to it:
    none skipped, none twice."""
    ts = [t for t, _ in report.frames_around(_entries(0.1), 0.45, 0.1)]
    assert len(ts) == 6 and ts[0] in (pytest.approx(0.2), pytest.approx(0.3))
    assert ts == pytest.approx([ts[0] + 0.1 * k for k in range(6)])


def test_frames_around_skip_times_without_a_snapshot():
    """Past the run's last snapshot (1.0 s) no frame is made up, and a breaking further than one interval from
    every snapshot has none."""
    assert [t for t, _ in report.frames_around(_entries(0.1), 0.93, 0.1)] == pytest.approx([0.7, 0.8, 0.9, 1.0])
    assert report.frames_around(_entries(0.1), 1.25, 0.1) == []


def test_vertical_stretch_keeps_equal_aspect_unless_the_panel_is_a_line():
    """The paper's Fig. 5 tank (H/D 0.65 on 20 deg, about 4.4 m by 1.3 m) is drawn at equal aspect; a 5 deg one
    (15.8 m by 1.4 m) with its heights stretched so that the panel is FIG5_MAX_ELONGATION times longer than high."""
    assert report.vertical_stretch(4.4, 1.3) == 1.0
    s = report.vertical_stretch(15.8, 1.4)
    assert s == pytest.approx(15.8 / 1.4 / report.FIG5_MAX_ELONGATION)
    assert 15.8 / (1.4 * s) == pytest.approx(report.FIG5_MAX_ELONGATION)
