"""Run in the background: `ifl_nb.widgets.worker.BackgroundRun`, the dialog's Run / Cancel,
and the verdict line (`ifl_nb.verdict`)."""

from __future__ import annotations

import threading
import time
from types import SimpleNamespace

import ipywidgets as w
import numpy as np
import pytest
from ifl_nb.widgets.worker import BackgroundRun, eta_text

from ifl_nb.editor import RunCancelled
from ifl_nb.verdict import verdict_line, verdict_warnings

LB_UNC = "Lifting-Body at Mach 0.8, Alpha 20, Qbar 400, h=3000 (ft) with 35 Uncertainties"
LB_SET = "Uncertainties at Mach=0.8, Alpha=20"


# ------------------------------------------------------------------ the worker
def test_worker_returns_at_once_and_reports_progress():
    release = threading.Event()
    states = []

    def target(progress):
        progress(0.25, "first step")
        release.wait(30)
        progress(0.5, "second step")
        return "the result"

    t0 = time.perf_counter()
    job = BackgroundRun(target, on_progress=states.append, tick=0.05).start()
    assert time.perf_counter() - t0 < 0.5
    assert job.running and not job.done.is_set()
    time.sleep(0.3)  # let the ticker refresh the estimate while the target waits
    st = job.state()
    assert st.fraction == 0.25 and st.message == "first step"
    assert st.left is not None and st.left == pytest.approx(3 * st.elapsed, rel=1e-6)
    assert "s elapsed, about" in st.text and st.text.startswith("first step")
    release.set()
    assert job.join(10)
    assert job.result == "the result" and not job.cancelled and job.error is None
    assert [s.message for s in states][:1] == ["first step"]
    assert "second step" in [s.message for s in states]
    assert eta_text(3.2, None) == "3 s elapsed, estimating the time left"


def test_worker_cancel_stops_a_long_step_within_a_second():
    """A step that never calls progress (a μ computation) is stopped by the asynchronous
    exception; ``except Exception`` inside it does not swallow the cancellation."""
    started = threading.Event()
    swallowed = []

    def target(progress):
        progress(0.1, "long step")
        started.set()
        t_end = time.perf_counter() + 60
        x = 0
        while time.perf_counter() < t_end:
            try:
                x += 1
            except Exception as exc:  # noqa: BLE001 - must not catch the cancellation
                swallowed.append(exc)
        return "finished"

    done = []
    job = BackgroundRun(target, on_done=done.append, tick=0.1).start()
    assert started.wait(10)
    t0 = time.perf_counter()
    job.cancel()
    assert job.join(1.5), "the run did not stop within 1.5 s of Cancel"
    assert time.perf_counter() - t0 < 1.5
    assert job.cancelled and job.result is None and not swallowed
    assert done == [job]


def test_worker_cancel_at_the_next_progress_call_and_no_stale_result():
    gate = threading.Event()

    def target(progress):
        gate.wait(10)
        progress(0.9, "almost")  # raises: cancelled meanwhile
        return "stale"

    job = BackgroundRun(target, tick=5.0).start()
    job.cancel()
    gate.set()
    assert job.join(5)
    assert job.cancelled and job.result is None

    # a target that ends normally just as Cancel comes: its result is dropped
    def quick(progress):
        return "late"

    job2 = BackgroundRun(quick, tick=5.0)
    job2._cancel.set()  # Cancel pressed before the end was handled
    job2.start()
    assert job2.join(5) and job2.result is None and job2.cancelled


def test_worker_prepare_is_not_interrupted():
    """Cancel during ``prepare`` (the imports) lets it finish, then skips the target."""
    inside, finished, ran = threading.Event(), [], []

    def prepare():
        inside.set()
        t_end = time.perf_counter() + 0.5
        while time.perf_counter() < t_end:
            pass
        finished.append(True)

    job = BackgroundRun(lambda p: ran.append(True), prepare=prepare, tick=0.05).start()
    assert inside.wait(10)
    job.cancel()
    assert job.join(5)
    assert finished == [True] and ran == [] and job.cancelled


def test_worker_reports_an_error():
    def target(progress):
        raise ValueError("bad input")

    job = BackgroundRun(target).start()
    assert job.join(5)
    assert isinstance(job.error, ValueError) and job.result is None
    assert issubclass(RunCancelled, BaseException) and not issubclass(RunCancelled, Exception)


# ------------------------------------------------------------------ the verdict line
def _part(name, omega, peak, crit, poles, delta=None, upper=0.8, lower=0.7):
    real = SimpleNamespace(
        mu_upper=upper,
        mu_lower=lower,
        margin_lower=1 / upper,
        margin_upper=1 / lower,
        peak_frequency=peak,
        critical_frequency=crit,
        delta=delta,
        closed_loop_pole=complex(0, crit),
        robustly_stable=True if upper < 1 else (False if lower >= 1 else None),
    )
    from ifl_nb.robustness import verdict_of

    return SimpleNamespace(
        name=name,
        omega=np.asarray(omega, float),
        closed_loop_poles=np.asarray(poles, complex),
        real=real,
        n_pairs=0,
        verdict=verdict_of(real.robustly_stable),
    )


def test_verdict_warns_of_grid_edge_peaks_and_poles_at_the_origin():
    edge = _part("coupled", [0.01, 0.1, 1.0], 0.01, 0.5, [-1.0, -2 + 1j, -2 - 1j], upper=661.0)
    an = SimpleNamespace(parts={"coupled": edge}, verdict="not robust")
    warns = verdict_warnings(an)
    assert len(warns) == 1
    assert "grid's lowest frequency (0.01 rad/s)" in warns[0] and "upper bound" in warns[0]
    line = verdict_line(an)
    assert line.startswith("NOT ROBUST: real mu in [0.7, 661], stability margin in")
    assert "\nWARNING: coupled: the peak of the mu upper bound sits at the grid's lowest" in line
    inner = _part("coupled", [0.01, 0.1, 1.0], 0.1, 0.1, [-1e-9, -1.0])
    an = SimpleNamespace(parts={"coupled": inner}, verdict="robust")
    warns = verdict_warnings(an)
    assert len(warns) == 1 and "a closed-loop pole at s = 0" in warns[0]
    # a peak at omega = 0 (certified point below the grid) is not a grid-edge peak
    zero = _part("coupled", [0.5, 2.0], 0.0, 0.0, [-1.0])
    assert verdict_warnings(SimpleNamespace(parts={"coupled": zero})) == []


# ------------------------------------------------------------------ the dialog
@pytest.fixture
def lb_dialog(tmp_path, data_dir):
    import shutil

    from ifl_nb.widgets import open_dialog

    path = tmp_path / "Lifting_Body.Inp"
    shutil.copyfile(data_dir / "Lifting_Body.Inp", path)
    return open_dialog(path, LB_UNC, LB_SET, omega=[0.5, 2.0])


def test_run_in_background_cancel_then_run_gives_the_verdict(lb_dialog):
    d = lb_dialog
    d._say("an old message")
    in_mu = threading.Event()
    d.progress_text.observe(
        lambda ch: in_mu.set() if "real mu" in ch["new"] else None, names="value"
    )
    t0 = time.perf_counter()
    d.buttons["run"].click()
    assert time.perf_counter() - t0 < 1.0, "Run blocked the kernel's thread"
    job = d.job
    assert job.running and d.buttons["run"].disabled
    assert d.status_text == "" and d.cancel.layout.display is None and not d.cancel.disabled
    assert d.on_run() is None  # a second Run while one works does nothing
    assert in_mu.wait(300), "the Run never reached the mu step"
    assert "s elapsed" in d.progress_text.value
    t1 = time.perf_counter()
    d.cancel.click()
    assert job.join(1.5), "Cancel did not stop the Run within 1.5 s"
    assert time.perf_counter() - t1 < 1.5
    assert d.last_run.cancelled and not d.last_run.ok and d.last_run.analysis is None
    assert "Run cancelled after" in d.status_text and "no result" in d.status_text
    assert d.verdict_text == "" and not any(isinstance(c, w.Image) for c in d.output.children)
    assert not d.buttons["run"].disabled and d.progress.layout.display == "none"
    assert d.cancel.layout.display == "none"

    # a Run after the Cancel works, and ends with the verdict line and the charts
    seen = []
    d.progress.observe(lambda ch: seen.append(ch["new"]), names="value")
    d.buttons["run"].click()
    assert d.job is not job and d.job.join(900)
    run = d.last_run
    assert run.ok, run.message
    assert len(seen) > 5 and seen[-1] == 1.0
    assert run.verdict == "robust"
    assert run.verdict.upper() in d.status_text and "Real mu" in d.status_text
    text = d.verdict_text
    assert text == run.verdict_line
    pitch = run.analysis.parts["pitch"]
    assert text.startswith("ROBUST (pitch): real mu in [")  # the part with the larger mu
    assert f"{pitch.real.mu_upper:.4g}]" in text
    assert f"stability margin in [{pitch.real.margin_lower:.3g}," in text
    assert "critical frequency omega = 0" in text
    names = text.split("largest contributors to the destabilising delta: ")[1].split(", ")
    assert len(names) == 3 and all(n in pitch.pair_labels for n in names)
    assert "WARNING" not in text  # peaks at omega = 0, not at a grid edge
    assert "color:#1b5e20" in d.verdict.value
    kinds = [c for c in d.output.children if isinstance(c, w.Image)]
    names = ["ifl-plot-mu", "ifl-plot-nichols", "ifl-plot-bode"]
    assert [k._dom_classes[0] for k in kinds] == names
    assert all(k.value[:8] == b"\x89PNG\r\n\x1a\n" and len(k.value) > 2000 for k in kinds)
    # "also write the model" was not ticked: no systems file or m-file beside the .Inp
    assert not d.write_model.value and d.last_files is None
    assert sorted(p.name for p in d.editor.path.parent.iterdir()) == ["Lifting_Body.Inp"]
