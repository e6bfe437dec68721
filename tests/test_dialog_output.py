"""The dialog's Run while it works and what it leaves: the live μ chart (points before the
Run ends), Nichols and Bode as soon as computed, and Flixan's Run output (the uncertain
model in a systems file and an m-file, when ticked)."""

from __future__ import annotations

import re
import shutil
import threading
import time
from pathlib import Path

import control
import numpy as np
import pytest

from ifl_nb.mu import robust_stability
from ifl_nb.systems import read_system, read_systems

LB_UNC = "Lifting-Body at Mach 0.8, Alpha 20, Qbar 400, h=3000 (ft) with 35 Uncertainties"
LB_SET = "Uncertainties at Mach=0.8, Alpha=20"
PNG = b"\x89PNG\r\n\x1a\n"
DATA = Path(__file__).resolve().parent.parent / "data"


@pytest.fixture(scope="module")
def ticked_run(tmp_path_factory):
    """One Run of the lifting body (2 frequencies) with "also write the model" ticked and a
    chosen folder that does not exist yet; what the screen showed while it worked."""
    from ifl_nb.widgets import open_dialog

    root = tmp_path_factory.mktemp("lb_output")
    path = root / "Lifting_Body.Inp"
    shutil.copyfile(DATA / "Lifting_Body.Inp", path)
    d = open_dialog(path, LB_UNC, LB_SET, omega=[0.5, 2.0])
    assert d.model_folder.value == str(root.resolve())  # beside the .Inp by default
    d.write_model.value = True
    d.model_folder.value = str(root / "models")
    seen: dict[str, tuple[bool, int, int]] = {}
    lock = threading.Lock()

    def watch(name):
        def cb(change):
            job = d.job
            with lock:
                if name not in seen and change["new"][:8] == PNG:
                    # (Run still working, live points, verdict shown yet)
                    seen[name] = (job.running, d.live.n_points, len(d.verdict_text))

        return cb

    d.buttons["run"].click()
    for name, img in d.charts.items():
        img.observe(watch(name), names="value")
    assert d.job.join(600)
    return d, root, seen


def test_the_mu_chart_grows_before_the_run_ends(ticked_run):
    d, _root, seen = ticked_run
    assert d.last_run.ok, d.last_run.message
    running, points, verdict_len = seen["mu"]
    assert running and points >= 1 and verdict_len == 0, seen
    # Nichols and Bode appeared while the Run still worked, before the verdict
    assert seen["nichols"][0] and seen["bode"][0] and seen["nichols"][2] == 0
    # every grid frequency of both parts, real and complex, reached the live chart
    curves = d.live.curves()
    assert set(curves) == {"pitch", "lateral"}
    for part in curves.values():
        assert set(part) == {"real Δ", "complex Δ"}
        for w, b in part.values():
            np.testing.assert_array_equal(w, [0.5, 2.0])
            assert np.all(b[:, 0] >= b[:, 1]) and np.all(b[:, 0] > 0)
    # the live points are the analysis' own grid values
    pitch = d.last_run.analysis.parts["pitch"].real
    w, b = curves["pitch"]["real Δ"]
    for wk, bk in zip(w, b, strict=True):
        k = int(np.flatnonzero(pitch.omega == wk)[0])
        np.testing.assert_array_equal(bk, pitch.bounds[k])
    # at the end the same Image widgets hold the final charts (updated in place)
    imgs = d.output.children[1:]
    assert [c._dom_classes[0] for c in imgs] == ["ifl-plot-mu", "ifl-plot-nichols", "ifl-plot-bode"]
    assert all(c is d.charts[n] for c, n in zip(imgs, ("mu", "nichols", "bode"), strict=True))
    assert all(c.value[:8] == PNG and c.layout.display is None for c in imgs)
    # Nichols and Bode are drawn once, when the loops are ready, and kept: they are the
    # charts the final result gives when drawn anew
    from ifl_nb.widgets.figures import run_pngs

    fresh = run_pngs(d.last_run)
    assert d.charts["nichols"].value == fresh["nichols"]
    assert d.charts["bode"].value == fresh["bode"]


def test_live_chart_draws_log_axes_with_the_mu_1_line():
    from ifl_nb.widgets.figures import LiveMuChart

    got = []
    drawn = threading.Event()
    chart = LiveMuChart(min_interval=0.05)
    chart.add("pitch", "real", 2.0, 0.8, 0.0)
    chart.start(lambda png: (got.append(png), drawn.set()))
    assert drawn.wait(30) and got[0][:8] == PNG  # the drawing thread drew the first point
    chart.add("pitch", "real", 0.5, 0.9, 0.7)
    chart.add("pitch", "complex", 0.5, 1.2, 1.1)
    t0 = time.perf_counter()
    while chart.drawings < 2 and time.perf_counter() - t0 < 30:
        time.sleep(0.01)
    chart.stop()
    n = len(got)
    assert n >= 2 and chart.n_points == 3
    chart.add("pitch", "real", 5.0, 0.5, 0.4)
    time.sleep(0.2)
    assert len(got) == n  # stopped: nothing drawn after stop() returned
    fig = chart.figure()
    (ax,) = fig.axes
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    assert any(ln.get_gid() == "mu=1" for ln in ax.get_lines())
    real_up = [ln for ln in ax.get_lines() if ln.get_label() == "real Δ upper"][0]
    np.testing.assert_array_equal(real_up.get_xdata(), [0.5, 2.0, 5.0])  # sorted by frequency
    np.testing.assert_array_equal(real_up.get_ydata(), [0.9, 0.8, 0.5])
    labels = [ln.get_label() for ln in ax.get_lines()]
    assert "complex Δ upper" in labels and "complex Δ lower" in labels
    assert "4 frequencies solved" in ax.get_title()


def test_on_point_only_observes():
    """robust_stability reports each grid frequency and gives the same result without it."""
    rng = np.random.default_rng(3)
    sys = control.ss(
        np.diag([-1.0, -2.0, -0.5]) + 0.1 * rng.normal(size=(3, 3)),
        rng.normal(size=(3, 3)),
        rng.normal(size=(3, 3)),
        0.1 * rng.normal(size=(3, 3)),
    )
    blk = [[-1, 0]] * 3
    om = np.array([0.1, 1.0, 10.0])
    got = []
    a = robust_stability(sys, blk, om, refine=False, on_point=lambda *p: got.append(p))
    b = robust_stability(sys, blk, om, refine=False)
    assert [p[0] for p in got] == list(om)
    for wk, up, lo in got:
        k = int(np.flatnonzero(a.omega == wk)[0])
        assert (up, lo) == tuple(a.bounds[k])
    for f in ("mu_upper", "mu_lower", "critical_frequency", "peak_frequency"):
        assert getattr(a, f) == getattr(b, f)
    np.testing.assert_array_equal(a.omega, b.omega)
    np.testing.assert_array_equal(a.bounds, b.bounds)


def _matlab(text: str, name: str) -> np.ndarray:
    """Matrix ``name`` of an m-file written by ifl_nb.systems.mfile_text."""
    m = re.search(rf"^{name} = \[ \.\.\.\n(.*?)^\];", text, re.S | re.M)
    if m is None:
        z = re.search(rf"^{name} = zeros\((\d+),(\d+)\);", text, re.M)
        return np.zeros((int(z.group(1)), int(z.group(2))))
    rows, row = [], []
    for line in m.group(1).splitlines():
        body = line.strip()
        end = body.endswith(";")
        row += [float(v) for v in body.rstrip(";").replace("...", "").split()]
        if end:
            rows.append(row)
            row = []
    return np.array(rows)


def test_run_writes_the_uncertain_model_to_a_systems_file_and_an_m_file(ticked_run):
    d, root, _seen = ticked_run
    files = d.last_files
    assert files is not None and files.ok, files
    qdr, mfile = root / "models" / "Lifting_Body.Qdr", root / "models" / "Lifting_Body_35Unc.m"
    assert files.systems_file == qdr and files.mfile == mfile
    assert qdr.is_file() and mfile.is_file()
    # the dialog says where
    shown = d.model_message.value
    assert str(qdr) in shown and str(mfile) in shown and "color:#1b5e20" in shown
    # the systems file reads back to the Run's augmented plant, bit for bit
    plant = d.last_run.plant
    aug = plant.augmented
    rec = read_system(qdr, LB_UNC)
    assert rec.n_pairs == plant.n_pairs == 35
    for m in "ABCD":
        np.testing.assert_array_equal(getattr(rec, m), np.asarray(getattr(aug, m)))
    assert rec.shape == (aug.ninputs, aug.noutputs, aug.nstates) == (43, 49, 10)
    assert rec.comments[0] == f"! Uncertainties: {LB_SET}"
    # the m-file: a function with the four matrices, right sizes and values
    text = mfile.read_text()
    assert text.startswith("function [A,B,C,D] = Lifting_Body_35Unc\n")
    assert "% Inputs = 8 + 35" in text and "% Outputs = 14 + 35" in text
    for m in "ABCD":
        np.testing.assert_array_equal(_matlab(text, m), np.asarray(getattr(aug, m)))


def test_a_second_write_replaces_the_system_and_keeps_the_others(ticked_run, tmp_path):
    d, _root, _seen = ticked_run
    from ifl_nb.systems import SystemRecord, write_system

    other = SystemRecord(
        "Another system", np.eye(1), np.ones((1, 1)), np.ones((1, 1)), np.zeros((1, 1)),
        ["u"], ["y"], ["x"],
    )  # fmt: skip
    write_system(tmp_path / "Lifting_Body.Qdr", other)
    for _ in range(2):
        assert d.editor.write_model(d.last_run, tmp_path).ok
    assert [s.title for s in read_systems(tmp_path / "Lifting_Body.Qdr")] == [
        "Another system",
        LB_UNC,
    ]


def test_an_unwritable_folder_is_reported_in_the_dialog(ticked_run, tmp_path, monkeypatch):
    d, _root, _seen = ticked_run
    done = d.last_run
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    # a stand-in for the analysis (the write is real): the Run's result at once
    monkeypatch.setattr(d.editor, "run", lambda **_kw: done)
    d.model_folder.value = str(blocker / "models")
    d.buttons["run"].click()
    assert d.job.join(60)
    assert d.last_run is done and d.verdict_text  # the Run itself is reported as usual
    files = d.last_files
    assert not files.ok and files.systems_file is None
    assert "could not write the model to" in d.model_message.value
    assert str(blocker / "models") in d.model_message.value
    assert "color:#b00020" in d.model_message.value
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file"]
    # unticked: nothing written, no message
    d.write_model.value = False
    d.model_folder.value = str(tmp_path)
    t0 = time.perf_counter()
    d.buttons["run"].click()
    assert d.job.join(60) and time.perf_counter() - t0 < 60
    assert d.last_files is None and d.model_message.value == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file"]
