"""The Python API equals the CLI bit for bit (issue 15, first must-hold)."""

import json

import numpy as np
import pytest

from conftest import read_csv

import dogfight
from dogfight import THESIS_RUNS

MODELS = ("standard", "zero-g", "vectogram")


def _terminal_arg(s):
    return ",".join(repr(float(v)) for v in s)


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("run", range(4))
def test_backward_json_equals_cli_for_runs_1_to_4(cli, run, model):
    s = THESIS_RUNS[run]
    ours = dogfight.backward(s, 10.0, model=model).json()
    theirs = cli.json("backward", "--model", model, "--terminal", _terminal_arg(s),
                      "--duration", "10", "--json")
    assert ours == theirs  # floats compared exactly (JSON floats round-trip)
    # and the start states bit for bit, explicitly
    for p in ("pursuer", "evader"):
        for k, v in theirs["start"][p].items():
            assert np.float64(ours["start"][p][k]).tobytes() == np.float64(v).tobytes()


def test_backward_csv_equals_cli(cli, tmp_path):
    s = THESIS_RUNS[2]
    csv = tmp_path / "run3.csv"
    cli.run("backward", "--model", "standard", "--terminal", _terminal_arg(s), "--duration", "10",
            "--sample-dt", "0.05", "--csv", str(csv))
    theirs = read_csv(csv)
    ours = dogfight.backward(s, 10.0, sample_dt=0.05).to_pandas()
    assert list(ours.columns) == list(theirs)
    for c in theirs:
        np.testing.assert_array_equal(ours[c].to_numpy(), theirs[c], err_msg=c)


@pytest.mark.parametrize("laws", [("pseudo", "pseudo"), ("app-b", "pure-pursuit"), ("pseudo-bang", "pseudo-energy")])
@pytest.mark.parametrize("run", range(4))
def test_simulate_equals_cli(cli, tmp_path, run, laws):
    start = tmp_path / "start.json"
    start.write_text(cli.run("backward", "--model", "standard", "--terminal",
                             _terminal_arg(THESIS_RUNS[run]), "--duration", "10", "--json").stdout)
    initial = json.loads(start.read_text())
    csv = tmp_path / "fwd.csv"
    theirs = cli.json("simulate", "--initial", str(start), "--pursuer", laws[0], "--evader", laws[1],
                      "--dt", "0.05", "--max-time", "20", "--json", "--csv", str(csv))
    ours = dogfight.simulate(initial, laws[0], laws[1], dt=0.05, max_time=20.0)
    assert ours.json() == theirs
    table = read_csv(csv)
    mine = ours.to_pandas()
    assert list(mine.columns) == list(table)
    for c in table:
        np.testing.assert_array_equal(mine[c].to_numpy(), table[c], err_msg=c)


def test_simulate_open_loop_replay_equals_cli(cli, tmp_path):
    s = THESIS_RUNS[0]
    start = tmp_path / "start.json"
    start.write_text(cli.run("backward", "--model", "zero-g", "--terminal", _terminal_arg(s),
                             "--duration", "10", "--json").stdout)
    theirs = cli.json("simulate", "--initial", str(start), "--pursuer", "open-loop",
                      "--evader", "open-loop", "--max-time", "12", "--json")
    ours = dogfight.simulate(dogfight.backward(s, 10.0, model="zero-g"), "open-loop", "open-loop",
                             max_time=12.0)
    assert ours.json() == theirs


@pytest.mark.parametrize("run", [0, 3])
def test_solve_equals_cli(cli, tmp_path, run):
    start = tmp_path / "start.json"
    start.write_text(cli.run("backward", "--model", "standard", "--terminal",
                             _terminal_arg(THESIS_RUNS[run]), "--duration", "10", "--json").stdout)
    theirs = cli.json("solve", "--initial", str(start), "--json")
    ours = dogfight.solve(json.loads(start.read_text())).json()
    theirs.pop("seconds")
    ours.pop("seconds")
    assert ours == theirs
    assert ours["converged"] and abs(ours["duration"] - 10.0) < 1e-6


def test_backward_batch_equals_sweep_backward_rows(cli, tmp_path):
    out = tmp_path / "sweep.csv"
    cli.run("sweep", "backward", "--random", "2000", "--seed", "5", "--duration", "10",
            "--out", str(out))
    theirs = read_csv(out)
    terminals = dogfight.random_terminals(2000, seed=5)
    np.testing.assert_array_equal(terminals, np.stack([theirs[f"s{k}"] for k in range(1, 8)], 1))
    batch = dogfight.backward_batch(terminals, 10.0)
    ours = batch.to_pandas()
    assert list(ours.columns) == list(theirs)
    assert (ours["stop"].to_numpy() == theirs["stop"]).all()
    for c in theirs:
        if c != "stop":
            np.testing.assert_array_equal(ours[c].to_numpy(dtype=float), theirs[c], err_msg=c)
    # the same rows whatever the thread count
    one = dogfight.backward_batch(terminals[:200], 10.0, threads=1)
    for k in ("start", "duration", "hamiltonian_max_abs", "rhs_evaluations"):
        np.testing.assert_array_equal(one[k], batch[k][:200])


def test_capture_region_equals_cli(cli, tmp_path):
    cli.run("capture-region", "--ratio", "0.9", "--grid", "6000:30000:3,-3000:1000:21,0:3000:11",
            "--verify", "0", "--no-png", "--out", str(tmp_path))
    theirs = read_csv(tmp_path / "classification.csv")
    ours = dogfight.capture_region(ratio=0.9, rho=(6000, 30000, 3), v_r=(-3000, 1000, 21),
                                   v_t=(0, 3000, 11)).to_pandas()
    assert len(ours) == len(theirs["rho"])
    for c in ("rho", "v_r", "v_t", "valid_positive"):
        np.testing.assert_array_equal(ours[c].to_numpy(dtype=float), theirs[c])
    assert (ours["class"].to_numpy() == theirs["class"]).all()
    np.testing.assert_array_equal(ours["value"].to_numpy(), theirs["value"])
    tangency = np.array(["" if isinstance(t, float) else t for t in theirs["tangency"]])
    assert (ours["tangency"].to_numpy() == tangency).all()
