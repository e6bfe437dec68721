"""Figures are created, saved as non-empty PNG, and markers sit at the right data."""

from __future__ import annotations

import control
import numpy as np
import pytest
from matplotlib.figure import Figure

from ifl_nb.analysis import margins
from ifl_nb.plots import plot_bode, plot_mu, plot_nichols, plot_time
from ifl_nb.simulation import simulate


def _by_gid(fig, gid):
    return [a for ax in fig.axes for a in ax.get_children() if a.get_gid() == gid]


def _png_ok(fig, tmp_path, name):
    p = tmp_path / name
    fig.savefig(p, dpi=60)
    data = p.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 2000


def test_plot_mu_peak_marker_and_unity_line(tmp_path):
    w = np.logspace(-2, 2, 300)
    upper = 0.4 + 0.5 * np.exp(-((np.log10(w) - 0.7) ** 2) / 0.01)  # peak 0.9 near 5 rad/s
    lower = 0.95 * upper
    comp = 1.4 * upper
    fig = plot_mu(
        {"real": (w, np.column_stack([upper, lower])), "complex": (w, comp)}, title="test"
    )
    assert isinstance(fig, Figure)
    (peak,) = _by_gid(fig, "peak:real")
    k = int(np.argmax(upper))
    assert peak.get_xdata()[0] == w[k] and peak.get_ydata()[0] == upper[k]
    (peak_c,) = _by_gid(fig, "peak:complex")
    assert peak_c.get_ydata()[0] == pytest.approx(comp.max())
    (one,) = _by_gid(fig, "mu=1")
    assert np.all(np.asarray(one.get_ydata()) == 1.0)
    _png_ok(fig, tmp_path, "mu.png")


@pytest.mark.parametrize("peak_at", [0.02, 1.0, 80.0])
def test_plot_mu_peak_note_stays_inside_the_axes(peak_at):
    """The peak's note (value, frequency, certified bound) is drawn inside the axes, also
    for a peak at the right edge of the grid (it used to run past it)."""

    class R:
        omega = np.logspace(-2, 2, 200)
        bounds = np.column_stack(
            [0.3 + 0.6 * np.exp(-((np.log10(omega / peak_at)) ** 2) / 0.02)] * 2
        )
        axis_certified = True
        mu_upper = 0.91
        intervals = np.array([[0.0, np.inf, 0.91]])

    fig = plot_mu({"real Δ": R()})
    fig.canvas.draw()
    (note,) = _by_gid(fig, "note:real Δ")
    assert "certified μ ≤ 0.91 for every ω" in note.get_text()
    box = note.get_window_extent()
    ax_box = fig.axes[0].get_window_extent()
    assert ax_box.x0 - 1 <= box.x0 and box.x1 <= ax_box.x1 + 1, (box, ax_box)
    assert ax_box.y0 - 1 <= box.y0 and box.y1 <= ax_box.y1 + 1, (box, ax_box)


def test_plot_mu_note_of_a_high_peak_stays_below_the_top():
    """Notebook 05's complex peak (μ 19.6 with the rest near 0.2, log axis) had its note
    written over the title: a peak near the top gets its note below it."""
    w = np.logspace(-3, 2, 200)
    up = 0.2 + 19.4 * np.exp(-((np.log10(w / 4.0)) ** 2) / 0.001)
    fig = plot_mu({"complex": (w, np.column_stack([up, 0.9 * up]))}, title="a title")
    fig.canvas.draw()
    (note,) = _by_gid(fig, "note:complex")
    box = note.get_window_extent()
    ax_box = fig.axes[0].get_window_extent()
    assert box.y1 <= ax_box.y1 + 1, (box, ax_box)


def test_plot_mu_from_result_object():
    class R:
        omega = np.array([1.0, 2.0, 3.0])
        bounds = np.array([[0.5, 0.4], [0.8, 0.7], [0.6, 0.1]])

    fig = plot_mu(R())
    (peak,) = _by_gid(fig, "peak:μ")
    assert (peak.get_xdata()[0], peak.get_ydata()[0]) == (2.0, 0.8)
    with pytest.raises(ValueError, match="shape"):
        plot_mu((np.ones(3), np.ones((4, 2))))


def test_nichols_margin_points_and_exclusion(tmp_path):
    s = control.tf("s")
    L = control.ss(2.0 / (s * (s + 1) * (s + 2)))
    w = np.logspace(-2, 2, 12000)
    m = margins(L, w)
    fig = plot_nichols(L, w, title="Nichols")
    (gm,) = _by_gid(fig, "gm")
    # gain margin point: on the -180 deg line, at -GM dB (GM = 20 log10(6/2))
    assert gm.get_xdata()[0] == pytest.approx(-180.0)
    assert gm.get_ydata()[0] == pytest.approx(-20 * np.log10(3.0), rel=1e-8)
    (pm,) = _by_gid(fig, "pm")
    assert pm.get_ydata()[0] == 0.0
    assert pm.get_xdata()[0] == pytest.approx(-180.0 + m.phase_margin_deg, abs=1e-3)
    boxes = _by_gid(fig, "exclusion")
    assert boxes and any(
        b.get_x() == pytest.approx(-210.0) and b.get_height() == pytest.approx(12.0) for b in boxes
    )
    # the curve itself: 12,000 points, gain in dB
    line = fig.axes[0].get_lines()[0]
    assert line.get_xdata().size == 12000
    np.testing.assert_allclose(
        line.get_ydata()[0],
        20 * np.log10(abs(2.0 / (1j * w[0] * (1j * w[0] + 1) * (1j * w[0] + 2)))),
    )
    _png_ok(fig, tmp_path, "nichols.png")


def test_bode_and_time_grid(tmp_path):
    s = control.tf("s")
    G = control.ss(1 / (s + 1))
    w = np.logspace(-2, 2, 200)
    fig = plot_bode(G, w, title="Bode")
    mag = fig.axes[0].get_lines()[0].get_ydata()
    np.testing.assert_allclose(mag, -10 * np.log10(1 + w**2), atol=1e-9)
    _png_ok(fig, tmp_path, "bode.png")

    sys = control.ss(
        [[-1.0, 0.0], [0.0, -2.0]],
        [[1.0], [1.0]],
        np.eye(2),
        np.zeros((2, 1)),
        inputs=["u"],
        outputs=["a", "b"],
    )
    t = np.linspace(0, 4, 101)
    r1 = simulate(sys, t, {"u": 1.0})
    r2 = simulate(sys, t, {"u": 2.0})
    fig = plot_time([r1, r2], ["b", "a"], labels=["1", "2"], ncols=2)
    assert [ax.get_title() for ax in fig.axes if ax.get_visible()] == ["b", "a"]
    np.testing.assert_allclose(fig.axes[0].get_lines()[1].get_ydata(), r2["b"])
    _png_ok(fig, tmp_path, "time.png")


@pytest.mark.parametrize("where", [1.5, 0.0, np.inf])
def test_plot_mu_marks_the_destabilising_delta_at_its_own_frequency(where):
    """A frequency-free lower bound (robust_stability's) sits between the evaluated points
    (the CMG spacecraft's at 1344 rad/s, between 549 and 1440): it is marked there with
    its value in the legend; at ω = 0 (in the label already) or ω = ∞ it is not drawn."""

    class R:
        omega = np.array([1.0, 2.0, 3.0])
        bounds = np.array([[0.5, 0.4], [0.8, 0.3], [0.6, 0.1]])
        mu_lower = 0.75
        critical_frequency = where

    fig = plot_mu({"real Δ": R()})
    marks = _by_gid(fig, "critical:real Δ")
    if not 0 < where < np.inf:
        assert marks == []
        return
    (mark,) = marks
    assert (mark.get_xdata()[0], mark.get_ydata()[0]) == (1.5, 0.75)
    texts = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "real Δ: destabilising Δ, μ ≥ 0.75 at 1.5 rad/s" in texts
