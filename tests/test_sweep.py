"""Robustness sweeps (issue #20): generators, results folder and resume, progress bar, bad
input, CLI, Dask."""

from __future__ import annotations

import os
import re
import signal
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from ifl_nb import sweep as sw
from ifl_nb.cli import main
from ifl_nb.inp import parse_inp

ROOT = Path(__file__).resolve().parent.parent
CMG = ROOT / "data" / "FlexSc_4CMG.Inp"
SAT = ROOT / "data" / "Satellite_RW.Inp"
LB = ROOT / "data" / "Lifting_Body.Inp"


def cheap_runner(case: sw.Case, options: sw.SweepOptions) -> dict:
    """A stand-in for the analysis: the margin is a function of the varied values."""
    row = sw._empty_row(case)
    x = sum(float(v) for v in case.values.values())
    row.update(pairs=3, mu_lower=0.5, mu_upper=0.6, margin_lower=1 / 0.6, margin_upper=2.0)
    row.update(critical_frequency_rad_s=1.0 + x, verdict="robust", seconds=0.0)
    if case.values.get("mass.ixx") == 13.0:
        raise AssertionError("never raised: the runner itself records errors")
    return row


def sleepy_runner(case: sw.Case, options: sw.SweepOptions) -> dict:
    time.sleep(0.5)
    return cheap_runner(case, options)


class Interrupt(Exception):
    pass


# ------------------------------------------------------------------------ generators
def test_field_paths_parse():
    assert sw.parse_field_path("cmgs[0].gimbal_axis[1]") == ("cmgs", 0, "gimbal_axis", 1)
    assert sw.parse_field_path("mass.ixx") == ("mass", "ixx")
    with pytest.raises(sw.SweepError):
        sw.parse_field_path("mass..ixx")


def test_dataset_cases_every_vehicle_in_file_order():
    cases = sw.dataset_cases([SAT, CMG])
    titles = [c.vehicle for c in cases]
    expected = [
        *parse_inp(SAT.read_text()).titles("vehicle"),
        *parse_inp(CMG.read_text()).titles("vehicle"),
    ]
    assert titles == expected and len(cases) == 3
    assert cases[0].text == SAT.read_text() and cases[0].controller_text is None


def test_grid_cases_apply_values_to_the_analysed_and_nominal_datasets():
    grid = {"cmgs[0].delta0": [0.0, 30.0], "cmgs[2].delta0": [-10.0, 10.0, 20.0]}
    cases = sw.grid_cases(CMG, grid)
    assert len(cases) == 6 and len({c.key for c in cases}) == 6
    assert cases[3].values == {"cmgs[0].delta0": 30.0, "cmgs[2].delta0": -10.0}
    inp = parse_inp(cases[3].text)
    for title in inp.titles("vehicle"):  # the nominal one too: the controller is re-designed
        d = [c.delta0 for c in inp.vehicle(title).cmgs]
        assert d == [30.0, 0.0, -10.0, 0.0], title
    kept = sw.grid_cases(CMG, grid, controller="keep")
    inp = parse_inp(kept[3].text)
    nominal = [c.delta0 for c in inp.vehicle(inp.titles("vehicle")[0]).cmgs]
    assert nominal == [0.0] * 4 and kept[3].controller_text == CMG.read_text()


def test_uncertainty_scale_scales_every_range():
    base = parse_inp(CMG.read_text())
    veh = base.vehicle(base.titles("vehicle")[1])
    u0 = base.uncertainties(veh.uncertainty_title)
    (case,) = sw.list_cases(CMG, [{"uncertainty.scale": 0.5}])
    u = parse_inp(case.text).uncertainties(veh.uncertainty_title)
    assert u.mass.ixx == pytest.approx(0.5 * u0.mass.ixx) and u0.mass.ixx > 0
    assert u.cmgs[1].h0 == pytest.approx(0.5 * u0.cmgs[1].h0)
    assert [f.freq for f in u.flex] == pytest.approx([0.5 * f.freq for f in u0.flex])


@pytest.mark.parametrize(
    "row, message",
    [
        ({"mass.ixxx": 1.0}, "no field 'ixxx'"),
        ({"wings[0].area": 1.0}, "no group 'wings'"),
        ({"cmgs[4].delta0": 1.0}, "has 4 cmgs"),
        ({"cmgs[0].gimbal_axis": 1.0}, "is a vector"),
        ({"mass.ixx": -5.0}, "out of range"),
        ({"uncertainty.scale": -1.0}, "out of range"),
        ({"mass.ixx": float("nan")}, "not a finite number"),
    ],
)
def test_bad_field_or_value_refused_before_any_case(row, message):
    with pytest.raises(sw.SweepError, match=message):
        sw.list_cases(CMG, [row])


# ------------------------------------------------------------------------ results file
def _cases(n: int) -> list[sw.Case]:
    return sw.list_cases(SAT, [{"mass.ixx": 1000.0 + k} for k in range(n)])


def _interrupted_after(k: int, ran: list[str]):
    """A runner that runs ``k`` cases (their keys appended to ``ran``), then interrupts."""

    def runner(case, options):
        if len(ran) == k:
            raise Interrupt
        ran.append(case.key)
        return cheap_runner(case, options)

    return runner


def test_resume_skips_the_finished_cases(tmp_path):
    cases, res = _cases(6), tmp_path / "r.parquet"
    ran: list[str] = []
    interrupted = _interrupted_after(3, ran)

    with pytest.raises(Interrupt):
        sw.run_sweep(cases, res, runner=interrupted)
    rows, digest = sw.read_results(res)
    assert len(rows) == 3 and digest == sw.sweep_hash(cases, sw.SweepOptions())
    seen: list[str] = []
    counts: list[tuple[int, int]] = []

    def counting(case, options):
        seen.append(case.key)
        return cheap_runner(case, options)

    df = sw.run_sweep(cases, res, runner=counting, progress=lambda d, t: counts.append((d, t)))
    assert seen == [c.key for c in cases[3:]]  # the 3 finished cases skipped
    assert list(df["case"]) == [c.key for c in cases] and len(sw.read_results(res)[0]) == 6
    assert counts[0] == (3, 6) and counts[-1] == (6, 6)
    sw.run_sweep(cases, res, runner=counting)  # all finished: nothing runs again
    assert len(seen) == 3


def test_results_of_another_sweep_are_refused(tmp_path):
    res = tmp_path / "r.parquet"
    sw.run_sweep(_cases(2), res, runner=cheap_runner)
    with pytest.raises(sw.SweepError, match="different sweep definition"):
        sw.run_sweep(_cases(3), res, runner=cheap_runner)
    with pytest.raises(sw.SweepError, match="different sweep definition"):
        sw.run_sweep(_cases(2), res, runner=cheap_runner, options=sw.SweepOptions(omega=(1.0,)))
    assert len(sw.read_results(res)[0]) == 2  # not mixed


def test_unwritable_or_foreign_results_path_refused(tmp_path):
    with pytest.raises(sw.SweepError, match="does not exist"):
        sw.run_sweep(_cases(1), tmp_path / "no" / "r.parquet", runner=cheap_runner)
    other = tmp_path / "other"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    with pytest.raises(sw.SweepError, match="not a sweep results folder"):
        sw.run_sweep(_cases(1), other, runner=cheap_runner)
    assert sorted(p.name for p in other.iterdir()) == ["notes.txt"]  # left as it was
    junk = tmp_path / "junk.parquet"
    junk.write_text("not parquet")
    with pytest.raises(sw.SweepError, match="not a sweep results file"):
        sw.run_sweep(_cases(1), junk, runner=cheap_runner)
    if os.geteuid() != 0:  # root writes anywhere
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o500)
        with pytest.raises(sw.SweepError, match="cannot write"):
            sw.run_sweep(_cases(1), ro / "r.parquet", runner=cheap_runner)


def test_bad_progress_or_retries_refused(tmp_path):
    with pytest.raises(TypeError, match="progress must be True"):
        sw.run_sweep(_cases(1), tmp_path / "r", runner=cheap_runner, progress="yes")
    with pytest.raises(sw.SweepError, match="retries must be an integer"):
        sw.run_sweep(_cases(1), tmp_path / "r", runner=cheap_runner, retries=-1)
    assert not (tmp_path / "r").exists()


# ------------------------------------------------------------------------ results folder
def _parts(folder: Path) -> list[Path]:
    return sorted(folder.glob(sw.PART_PREFIX + "*.parquet"))


def test_one_part_per_case_and_finished_parts_are_never_rewritten(tmp_path):
    pd = pytest.importorskip("pandas")
    cases, res = _cases(5), tmp_path / "r.parquet"
    ran: list[str] = []
    interrupted = _interrupted_after(2, ran)

    with pytest.raises(Interrupt):
        sw.run_sweep(cases, res, runner=interrupted, progress=False)
    first = {p.name: p.stat() for p in _parts(res)}
    assert len(first) == 2 and (res / sw.META_FILE).is_file()
    df = sw.run_sweep(cases, res, runner=cheap_runner, progress=False)
    after = {p.name: p.stat() for p in _parts(res)}
    assert len(after) == 5 and len(df) == 5
    for name, st in first.items():  # the two finished parts are untouched
        assert (after[name].st_ino, after[name].st_mtime_ns) == (st.st_ino, st.st_mtime_ns)
    rows, digest = sw.read_results(res)
    assert list(rows["case"]) == [c.key for c in cases]
    assert digest == sw.sweep_hash(cases, sw.SweepOptions())
    assert rows.equals(df)
    plain = pd.read_parquet(res)  # a plain Parquet dataset too
    assert sorted(plain["case"]) == sorted(c.key for c in cases)


def test_a_write_that_fails_midway_leaves_no_part(tmp_path, monkeypatch):
    import pyarrow.parquet as pq

    cases, res = _cases(4), tmp_path / "r.parquet"
    real = pq.write_table
    calls: list[int] = []

    def failing(table, where, **kw):
        calls.append(1)
        if len(calls) == 3:  # the third case: half a file, then the disk is full
            where.write(b"PAR1" + b"\0" * 40)
            raise OSError(28, "No space left on device")
        return real(table, where, **kw)

    monkeypatch.setattr(pq, "write_table", failing)
    with pytest.raises(OSError, match="No space"):
        sw.run_sweep(cases, res, runner=cheap_runner, progress=False)
    monkeypatch.setattr(pq, "write_table", real)
    assert len(_parts(res)) == 2
    assert [p.name for p in res.iterdir() if p.name.startswith(".")] == []  # no leftover
    assert len(sw.read_results(res)[0]) == 2
    assert len(sw.run_sweep(cases, res, runner=cheap_runner, progress=False)) == 4


def test_a_damaged_part_is_reported_and_its_case_runs_again(tmp_path):
    cases, res = _cases(4), tmp_path / "r.parquet"
    sw.run_sweep(cases, res, runner=cheap_runner, progress=False)
    bad = _parts(res)[1]
    data = bad.read_bytes()
    bad.write_bytes(data[: len(data) // 2])  # e.g. lost by a power cut after the rename
    leftover = res / f".{_parts(res)[0].name}.x1.tmp"  # an interrupted write
    leftover.write_bytes(b"PAR1")
    with pytest.raises(sw.SweepError, match=f"1 damaged part.*{bad.name}"):
        sw.read_results(res)
    seen: list[str] = []

    def counting(case, options):
        seen.append(case.key)
        return cheap_runner(case, options)

    with pytest.warns(UserWarning, match="damaged part"):
        df = sw.run_sweep(cases, res, runner=counting, progress=False)
    assert len(seen) == 1 and len(df) == 4  # only the damaged part's case ran again
    assert not leftover.exists() and (res / f"_damaged-{bad.name}").is_file()
    rows, _ = sw.read_results(res)
    assert list(rows["case"]) == [c.key for c in cases]


def test_a_part_of_another_sweep_is_refused(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    sw.run_sweep(_cases(2), a, runner=cheap_runner, progress=False)
    sw.run_sweep(_cases(3), b, runner=cheap_runner, progress=False)
    stray = _parts(b)[2]
    (a / stray.name).write_bytes(stray.read_bytes())
    with pytest.raises(sw.SweepError, match="different sweep definition"):
        sw.read_results(a)
    with pytest.raises(sw.SweepError, match="different sweep definition"):
        sw.run_sweep(_cases(2), a, runner=cheap_runner, progress=False)


def test_a_results_file_of_the_earlier_format_is_converted(tmp_path):
    import pyarrow as pa
    import pyarrow.parquet as pq

    cases, res = _cases(3), tmp_path / "old.parquet"
    digest = sw.sweep_hash(cases, sw.SweepOptions())
    rows = [cheap_runner(c, sw.SweepOptions()) for c in cases[:2]]
    table = pa.Table.from_pylist(rows)
    table = table.replace_schema_metadata({sw.META_KEY: digest.encode()})
    pq.write_table(table, res)
    assert sw.check_results(res, cases, sw.SweepOptions()) == 2
    seen: list[str] = []

    def counting(case, options):
        seen.append(case.key)
        return cheap_runner(case, options)

    df = sw.run_sweep(cases, res, runner=counting, progress=False)
    assert seen == [cases[2].key] and len(df) == 3 and res.is_dir()
    assert [p.name for p in tmp_path.iterdir()] == ["old.parquet"]  # nothing left beside


# ------------------------------------------------------------------------ progress bar
def _counts(text: str, total: int) -> list[int]:
    """The case counts a text bar showed, in order (a redraw of the same count once)."""
    out: list[int] = []
    for m in re.findall(rf"(\d+)/{total} ", text):
        if not out or out[-1] != int(m):
            out.append(int(m))
    return out


def test_the_progress_bar_counts_cases_and_resumed_ones(tmp_path, capsys):
    cases, res = _cases(5), tmp_path / "r.parquet"
    ran: list[str] = []
    interrupted = _interrupted_after(2, ran)

    with pytest.raises(Interrupt):
        sw.run_sweep(cases, res, runner=interrupted)
    err = capsys.readouterr().err
    assert _counts(err, 5) == [0, 1, 2] and "case" in err
    sw.run_sweep(cases, res, runner=cheap_runner)  # resumed: starts at 2 of 5
    out, err = capsys.readouterr()
    assert _counts(err, 5) == [2, 3, 4, 5] and out == ""
    sw.run_sweep(cases, res, runner=cheap_runner)  # finished: 5/5 at once
    assert _counts(capsys.readouterr().err, 5) == [5]


def test_progress_false_prints_nothing(tmp_path, capsys):
    sw.run_sweep(_cases(3), tmp_path / "r", runner=cheap_runner, progress=False)
    assert capsys.readouterr() == ("", "")
    sw.run_sweep(_cases(3), tmp_path / "s", runner=cheap_runner, progress=None)
    assert capsys.readouterr() == ("", "")


def test_a_failing_case_is_recorded_and_the_sweep_goes_on(tmp_path):
    cases = sw.dataset_cases([CMG])  # the nominal vehicle has no uncertainty set
    opts = sw.SweepOptions(omega=(0.1, 1.0))

    def first_real(case, options):
        if case.vehicle.endswith("(Uncertainties)"):
            return cheap_runner(case, options)
        return sw.run_case(case, options)

    df = sw.run_sweep(cases, tmp_path / "r.parquet", runner=first_real, options=opts)
    assert df["verdict"].tolist() == ["error", "robust"]
    assert "no parameter varies" in df["error"][0] and df["error"][1] == ""


@pytest.mark.slow
def test_one_real_analysis_case(tmp_path):
    # the lifting body: the cheapest whole analysis of the four (two parts, 35 pairs)
    (case,) = sw.list_cases(LB, [{"uncertainty.scale": 1.0}])
    opts = sw.SweepOptions(omega=tuple(np.logspace(-1, 1, 3)))
    df = sw.run_sweep([case], tmp_path / "r.parquet", options=opts)
    row = df.iloc[0]
    assert row["error"] == "", row["error"]
    assert row["pairs"] > 0 and row["verdict"] in ("robust", "not robust", "inconclusive")
    assert 0 < row["mu_lower"] <= row["mu_upper"]
    assert row["margin_lower"] == pytest.approx(1 / row["mu_upper"], rel=1e-6)
    assert row["seconds"] > 0


#: A cheap look at the CMG spacecraft (63 real parameters): one μ frequency, no whole-axis
#: certificate, no crossing search; both ways below use the same options.
CMG_CHEAP = sw.SweepOptions(omega=(1.0,), certify=False, mu_options={"refine": False})


@pytest.mark.slow  # two analyses of 63 real parameters: ~7 s each on a shared core
def test_a_cmg_case_through_the_sweep_agrees_with_a_direct_analysis(tmp_path):
    from ifl_nb.robustness import analyse

    (case,) = sw.list_cases(CMG, [{"cmgs[2].delta0": 60.0}])
    df = sw.run_sweep([case], tmp_path / "r", options=CMG_CHEAP, progress=False)
    row = df.iloc[0]
    assert row["error"] == "", row["error"]
    path = tmp_path / "case.Inp"
    path.write_text(case.text, encoding="utf-8")
    inp = parse_inp(case.text)
    assert [c.delta0 for c in inp.vehicle(case.vehicle).cmgs] == [0.0, 0.0, 60.0, 0.0]
    a = analyse(
        path, case.vehicle, omega=np.array([1.0]), complex_mu=False, certify=False,
        mu_options={"refine": False},
    )  # fmt: skip
    (part,) = a.parts.values()
    assert row["pairs"] == a.n_pairs > 50 and row["verdict"] == a.verdict
    assert row["worst_part"] == part.name
    assert row["mu_upper"] == pytest.approx(part.real.mu_upper, rel=1e-9)
    assert row["mu_lower"] == pytest.approx(part.real.mu_lower, rel=1e-9)
    assert row["margin_lower"] == pytest.approx(part.real.margin_lower, rel=1e-9)
    assert row["critical_frequency_rad_s"] == pytest.approx(part.real.critical_frequency)
    assert 0 < row["mu_lower"] <= row["mu_upper"]


def test_the_analysis_options_are_checked_and_change_the_definition():
    from ifl_nb.robustness import analyse

    with pytest.raises(ValueError, match="not mu_options"):
        analyse(CMG, mu_options={"certify": False})
    with pytest.raises(sw.SweepError, match="not mu_options"):
        sw.SweepOptions(mu_options={"certify": True})
    with pytest.raises(sw.SweepError, match="certify must be True or False"):
        sw.SweepOptions(certify="no")
    cases = _cases(1)
    base = sw.sweep_hash(cases, sw.SweepOptions())
    assert sw.SweepOptions().as_json() == {"omega": None, "complex_mu": False, "ifl_options": {}}
    assert sw.sweep_hash(cases, sw.SweepOptions(certify=False)) != base
    assert sw.sweep_hash(cases, sw.SweepOptions(mu_options={"cert_tol": 0.05})) != base


def test_plots(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    grid = {"mass.ixx": [1000.0, 2000.0, 3000.0], "mass.iyy": [1000.0, 2000.0]}
    df = sw.run_sweep(sw.grid_cases(SAT, grid), tmp_path / "r.parquet", runner=cheap_runner)
    fig = sw.plot_margin(df[df["mass.iyy"] == 1000.0], "mass.ixx")
    assert fig.axes[0].get_xlabel() == "mass.ixx"
    fig = sw.plot_margin_map(df, "mass.ixx", "mass.iyy")
    assert fig.axes[0].get_ylabel() == "mass.iyy"


# ------------------------------------------------------------------------ CLI
def test_cli_bad_input_is_one_line_exit_2(tmp_path, capsys):
    res = str(tmp_path / "r.parquet")
    assert main(["sweep", str(CMG), "--results", res, "--set", "mass.ixxx=1,2"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("ifl-nb: error:") and "ixxx" in err and "\n" not in err
    assert main(["sweep", str(CMG), "--results", res, "--set", "mass.ixx=a"]) == 2
    (tmp_path / "afile").write_text("")
    bad = str(tmp_path / "afile" / "r.parquet")
    assert main(["sweep", str(CMG), "--results", bad, "--set", "mass.ixx=1"]) == 2
    assert main(["sweep", str(CMG), "--results", res, "--workers", "1", "--scheduler", "x"]) == 2
    assert not Path(res).exists()


def test_cli_scheduler_unreachable(tmp_path, capsys):
    res = str(tmp_path / "r.parquet")
    args = ["sweep", str(SAT), "--results", res, "--set", "mass.ixx=1000"]
    assert main([*args, "--scheduler", "tcp://127.0.0.1:9"]) == 2
    assert "unreachable" in capsys.readouterr().err and not Path(res).exists()


def test_cli_sweep_runs_and_resumes(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(sw, "run_case", cheap_runner)
    res = str(tmp_path / "r.parquet")
    args = ["sweep", str(SAT), "--results", res, "--set", "mass.ixx=1000,2000", "--points", "3"]
    assert main(args) == 0
    out, err = capsys.readouterr()
    assert "robust" in out and "(2 cases)" in out
    assert _counts(err, 2)[-1] == 2  # the bar, on stderr
    assert len(sw.read_results(res)[0]) == 2
    assert main([*args, "--no-progress"]) == 0
    out, err = capsys.readouterr()
    assert "resuming: 2 of 2 cases" in out and _counts(err, 2) == []
    assert main([*args[:-1], "4"]) == 2  # another definition (grid) on the same file


# ------------------------------------------------------------------------ Dask
@pytest.fixture
def cluster():
    distributed = pytest.importorskip("dask.distributed")
    import cloudpickle

    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, host="127.0.0.1", dashboard_address=None
    ) as lc, distributed.Client(lc) as client:  # fmt: skip
        yield client
    cloudpickle.unregister_pickle_by_value(sys.modules[__name__])


def test_dask_sweep_matches_serial(cluster, tmp_path, capsys):
    cases = _cases(4)
    serial = sw.run_sweep(cases, tmp_path / "a.parquet", runner=cheap_runner, progress=False)
    capsys.readouterr()
    dist = sw.run_sweep(cases, tmp_path / "b.parquet", runner=cheap_runner, client=cluster)
    assert _counts(capsys.readouterr().err, 4) == [0, 1, 2, 3, 4]  # the bar, as futures finish
    cols = ["case", "critical_frequency_rad_s", "verdict"]
    assert dist[cols].equals(serial[cols])


def test_a_killed_worker_loses_no_case(cluster, tmp_path):
    cases, res = _cases(12), tmp_path / "r.parquet"
    pids = list(cluster.run(os.getpid).values())
    killed: list[int] = []

    def progress(done: int, total: int) -> None:
        if done >= 2 and not killed:  # a case is running on each worker by now
            os.kill(pids[0], signal.SIGKILL)
            killed.append(pids[0])

    df = sw.run_sweep(cases, res, runner=sleepy_runner, client=cluster, progress=progress)
    assert killed
    assert list(df["case"]) == [c.key for c in cases]  # every case, once
    rows, _ = sw.read_results(res)  # the file is valid and complete
    assert sorted(rows["case"]) == sorted(c.key for c in cases)
    lost = df[df["error"] != ""]
    assert (df["verdict"] == "robust").sum() + len(lost) == 12
    assert all("Killed" in e or "died" in e for e in lost["error"])


def test_a_kept_controller_is_designed_once_on_the_base_text():
    (case,) = sw.list_cases(SAT, [{"mass.ixx": 1500.0}], controller="keep")
    assert case.controller_text == SAT.read_text() and case.text != case.controller_text
    first = sw._kept_controller(case.controller_text, case.vehicle)
    assert hasattr(first, "close")
    assert sw._kept_controller(case.controller_text, case.vehicle) is first
