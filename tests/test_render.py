"""The helper process that draws the live μ chart (`ifl_nb.render`): the same picture as a
drawing made here, a fallback when there is no process, a drawing abandoned on stop."""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest

from ifl_nb.render import Renderer, live_mu_figure, live_mu_png

PNG = b"\x89PNG\r\n\x1a\n"
CURVES = {
    "pitch": {
        "real Δ": (np.array([0.1, 1.0, 10.0]), np.array([[0.4, 0.3], [0.9, 0.0], [0.2, 0.1]])),
        "complex Δ": (np.array([1.0]), np.array([[1.5, 1.2]])),
    },
    "lateral": {"real Δ": (np.array([2.0]), np.array([[0.5, 0.5]]))},
}


@pytest.fixture
def helper():
    r = Renderer()
    r.start()
    yield r
    r.shutdown()


def _wait_ready(r: Renderer, timeout: float = 120.0) -> None:
    t0 = time.perf_counter()
    while not r.in_process and time.perf_counter() - t0 < timeout:
        time.sleep(0.05)
    assert r.in_process, "the helper process did not start"


def test_the_helper_process_draws_the_same_picture(helper):
    _wait_ready(helper)
    drawn = helper.draw(live_mu_png, CURVES)
    assert drawn[:8] == PNG
    assert drawn == live_mu_png(CURVES)  # byte for byte the drawing made here


def test_the_live_figure_has_a_log_axes_per_part():
    fig = live_mu_figure(CURVES)
    assert len(fig.axes) == 2
    for ax in fig.axes:
        assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    assert "4 frequencies solved" in fig.axes[0].get_title()
    # a lower bound of 0 is not drawn (it cannot sit on the log axis)
    low = [ln for ln in fig.axes[0].get_lines() if ln.get_label() == "real Δ lower"][0]
    assert np.isnan(low.get_ydata()[1]) and low.get_ydata()[0] == 0.3


def test_without_a_process_the_drawing_is_made_here():
    r = Renderer()
    r.shutdown()  # as when no process can be started
    assert not r.in_process
    caller = []

    def draw(x):
        caller.append(threading.current_thread())
        return b"png " + x

    assert r.draw(draw, b"here") == b"png here"
    assert caller == [threading.current_thread()]


def test_a_drawing_is_abandoned_when_cancelled(helper):
    _wait_ready(helper)
    t0 = time.perf_counter()
    assert helper.draw(time.sleep, 3.0, cancelled=lambda: True) is None
    assert time.perf_counter() - t0 < 2.0  # did not wait for the 3 s "drawing"


def test_the_live_chart_uses_the_helper_process():
    from ifl_nb.widgets.figures import LiveMuChart

    from ifl_nb.render import renderer

    renderer().start()
    _wait_ready(renderer())
    got = []
    chart = LiveMuChart(min_interval=0.05)
    chart.add("pitch", "real", 2.0, 0.8, 0.1)
    chart.start(got.append)
    t0 = time.perf_counter()
    while not got and time.perf_counter() - t0 < 60:
        time.sleep(0.02)
    chart.stop()
    assert got and got[0] == live_mu_png(chart.curves())
    assert chart.process_drawings == chart.drawings >= 1
