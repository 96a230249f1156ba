"""The solver functions: results, tables, and bad arguments raising the CLI's messages."""

import math

import numpy as np
import pytest

import dogfight
from dogfight import THESIS_RUNS

RUN1 = ",".join(repr(v) for v in THESIS_RUNS[0])


def test_backward_result_arrays_keep_the_invariants():
    r = dogfight.backward(THESIS_RUNS[1], 10.0, sample_dt=0.1)
    n = len(r.t)
    assert r.pursuer.shape == (n, 9) and r.costates.shape == (n, 2, 6) and r.controls.shape == (n, 2, 2)
    assert r.t[0] == 0.0 and r.t[-1] == pytest.approx(-10.0)
    assert np.abs(r.hamiltonian).max() < 1e-6  # H = 0 along a minimax path (Eq. 4-57)
    # the flight columns agree with each other: v = |(vx, vy, vz)|
    np.testing.assert_allclose(np.linalg.norm(r.pursuer[:, 3:6], axis=1), r.pursuer[:, 6], rtol=1e-12)
    assert r.start["pursuer"]["v"] == r.pursuer[-1, 6]


def test_tables_convert_to_pandas_and_arrow():
    r = dogfight.backward(THESIS_RUNS[0], 3.0, model="vectogram")
    df, tab = r.to_pandas(), r.to_arrow()
    assert list(df.columns) == tab.column_names and "p_l1" in df.columns and len(df) == len(r.t)
    b = dogfight.backward_batch(dogfight.random_terminals(5, seed=1), [1.0, 2.0, 3.0, 4.0, 5.0])
    assert b["start"].shape == (5, 2, 6) and list(b["duration"]) == [1.0, 2.0, 3.0, 4.0, 5.0]
    assert b.to_arrow().num_rows == 5
    reg = dogfight.capture_region(run=2, rho=(6000, 12000, 2), v_r=(-2000, 0, 3), v_t=(0, 1000, 4))
    assert reg["class"].shape == (2, 3, 4) and len(reg.to_pandas()) == 24


def test_simulate_accepts_a_plain_initial_dict():
    start = dogfight.backward(THESIS_RUNS[0], 10.0).start
    plain = {p: {k: start[p][k] for k in ("x", "y", "z", "v", "gamma", "chi")} for p in start}
    a = dogfight.simulate(plain, max_time=12.0)
    assert a.outcome == "captured" and abs(a.capture_time - 10.0) < 0.5
    assert a.pursuer.shape == (len(a.t), 9) and a.roots.shape == (len(a.t), 2, 4)


def test_solve_reports_no_solution_without_raising():
    far = {"pursuer": {"x": 0, "y": 0, "z": 0, "v": 700, "gamma": 0, "chi": 0},
           "evader": {"x": 60000, "y": 0, "z": 0, "v": 1400, "gamma": 0, "chi": 0}}
    s = dogfight.solve(far, max_iterations=5)
    assert not s.converged and s.reason and s.duration is None


def test_backward_errors_are_the_clis(cli):
    bad = RUN1.replace("0.001", "nan", 1)
    theirs = cli.error("backward", "--model", "standard", "--terminal", bad, "--duration", "10")
    with pytest.raises(dogfight.Error) as e:
        dogfight.backward([1200, math.nan, 0.001, 0.001, 1100, -0.001, -0.001], 10.0)
    assert str(e.value) == "terminal.s2: must be a finite number, got NaN"
    assert theirs.endswith(str(e.value))
    with pytest.raises(ValueError) as e:
        dogfight.backward(THESIS_RUNS[0], -1.0)
    assert cli.error("backward", "--model", "standard", "--terminal", RUN1, "--duration", "-1") == str(e.value)
    with pytest.raises(ValueError) as e:
        dogfight.backward(THESIS_RUNS[0], 1.0, model="zero_g_plus")
    assert cli.error("backward", "--model", "zero_g_plus", "--terminal", RUN1, "--duration", "1").endswith(str(e.value))
    with pytest.raises(ValueError) as e:
        dogfight.backward(THESIS_RUNS[0], 1.0, clmax=-1)
    assert cli.error("backward", "--model", "standard", "--terminal", RUN1, "--duration", "1", "--clmax", "-1").endswith(str(e.value))
    with pytest.raises(ValueError, match="^terminal: needs exactly seven numbers S1..S7, got 3"):
        dogfight.backward([1, 2, 3], 1.0)
    with pytest.raises(ValueError, match="^terminal: must be a sequence of numbers"):
        dogfight.backward("fast", 1.0)


def test_simulate_errors_are_the_clis(cli, tmp_path):
    start = tmp_path / "s.json"
    start.write_text(cli.run("backward", "--model", "standard", "--terminal", RUN1, "--duration", "10", "--json").stdout)
    initial = dogfight.backward(THESIS_RUNS[0], 10.0)
    for args, kwargs in [
        (["--pursuer", "kamikaze", "--evader", "pseudo"], {"pursuer": "kamikaze"}),
        (["--pursuer", "pseudo", "--evader", "vectogram"], {"evader": "vectogram"}),
        (["--pursuer", "pseudo", "--evader", "pseudo", "--dt", "nan"], {"dt": math.nan}),
        (["--pursuer", "pseudo", "--evader", "pseudo", "--max-time", "0"], {"max_time": 0.0}),
    ]:
        with pytest.raises(dogfight.Error) as e:
            dogfight.simulate(initial, **kwargs)
        assert cli.error("simulate", "--initial", str(start), *args) == str(e.value)
    with pytest.raises(dogfight.Error, match="^start.evader.chi: missing"):
        dogfight.simulate({"start": {"pursuer": initial.start["pursuer"], "evader": {"x": 1, "y": 2, "z": 3, "v": 4, "gamma": 0}}})
    with pytest.raises(dogfight.Error, match="^initial.pursuer.x: must be a number"):
        dogfight.simulate({"pursuer": {"x": "here"}, "evader": {}})


def test_batch_and_region_errors_name_the_argument():
    with pytest.raises(dogfight.Error, match=r"^terminals: must have shape \(N, 7\)"):
        dogfight.backward_batch(np.zeros((3, 6)), 1.0)
    t = dogfight.random_terminals(3, seed=2)
    t[1, 3] = np.nan
    with pytest.raises(dogfight.Error, match=r"^terminals\[1\].s4: must be a finite number, got NaN"):
        dogfight.backward_batch(t, 1.0)
    with pytest.raises(dogfight.Error, match=r"^duration: must be a number or an array of one per row"):
        dogfight.backward_batch(dogfight.random_terminals(3), [1.0, 2.0])
    with pytest.raises(dogfight.Error, match=r"^duration\[0\]: must be positive, got 0"):
        dogfight.backward_batch(dogfight.random_terminals(3), 0.0)
    with pytest.raises(dogfight.Error, match="^threads: must be at least 1"):
        dogfight.backward_batch(dogfight.random_terminals(3), 1.0, threads=0)
    with pytest.raises(dogfight.Error, match="^fp: must be positive"):
        dogfight.capture_region(fp=-1.0, fe=100.0)
    with pytest.raises(dogfight.Error, match="^v_r: inverted or empty range"):
        dogfight.capture_region(run=1, v_r=(10.0, 0.0, 5))
    with pytest.raises(dogfight.Error, match="^run: must be 1, 2, 3 or 4"):
        dogfight.capture_region(run=7)
    # The grid's size is bounded before anything is allocated.
    with pytest.raises(dogfight.Error, match="^rho, v_r, v_t: 8000000000 starts is more than"):
        dogfight.capture_region(run=1, rho=(6e3, 1e4, 2000), v_r=(-1e3, 0, 2000), v_t=(0, 1e3, 2000))
    with pytest.raises(dogfight.Error, match="^rho: must be positive"):
        dogfight.capture_region(run=1, rho=(0.0, 1e4, 3))


def test_not_usable_rows_are_reported_as_the_sweep_does():
    t = np.array([[700, 0.0, 0.0, 0.0, 1400, 0.0, 0.0]])  # a faster evader ahead: opening at t_f
    b = dogfight.backward_batch(t, 1.0)
    assert list(b["stop"]) == ["not_usable"] and b["duration"][0] == 0.0 and np.isnan(b["start"]).all()
