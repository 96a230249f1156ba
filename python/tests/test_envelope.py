"""dogfight.envelope against ``dogfight envelope``: the same cells, bit for bit, as the
CLI's envelope.csv; the same summary (timings apart); the same one-line errors."""

import json
import math

import numpy as np
import pytest

import dogfight
from conftest import read_csv

SCENARIO = """
[pursuer]
k_t = 20.0
cl_max = 1.0
[envelope]
pursuer = { v = 1000.0, gamma = 0.0 }
evader = { v = 900.0, gamma = 0.0, chi = 2.5, dz = 500.0 }
x = { min = 6000.0, max = 18000.0, n = 4 }
y = { min = -6000.0, max = 6000.0, n = 3 }
max_time = 20.0
laws = ["pseudo", "pure-pursuit"]
play_optimal = false
seed_stride = 3
loss_samples = 2
verify_samples = 2
verify_plays = false
"""

DICT = {
    "pursuer": {"k_t": 20.0, "cl_max": 1.0},
    "envelope": {
        "pursuer": {"v": 1000.0, "gamma": 0.0},
        "evader": {"v": 900.0, "gamma": 0.0, "chi": 2.5, "dz": 500.0},
        "x": {"min": 6000.0, "max": 18000.0, "n": 4},
        "y": {"min": -6000.0, "max": 6000.0, "n": 3},
        "max_time": 20.0,
        "laws": ["pseudo", "pure-pursuit"],
        "play_optimal": False,
        "seed_stride": 3,
        "loss_samples": 2,
        "verify_samples": 2,
        "verify_plays": False,
    },
}


@pytest.fixture(scope="module")
def solved(tmp_path_factory, cli):
    d = tmp_path_factory.mktemp("envelope")
    path = d / "scenario.toml"
    path.write_text(SCENARIO)
    cli.run("envelope", "--scenario", str(path), "--out", str(d / "out"), "--threads", "1")
    return path, d / "out", dogfight.envelope(str(path), threads=2)


def same(a, b):
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def test_cells_equal_the_cli_csv_exactly(solved):
    _, out, env = solved
    csv = read_csv(out / "envelope.csv")
    cols = env.columns()
    assert list(cols) == list(csv), "the CSV's columns, in its order"
    n = len(csv["x"])
    assert n == 12
    for name, want in csv.items():
        got = cols[name]
        assert len(got) == n, name
        for k in range(n):
            w = want[k]
            g = got[k]
            if got.dtype == object:
                # text: read_csv makes an all-empty column NaN
                w = "" if (isinstance(w, float) and math.isnan(w)) else w
                assert isinstance(g, str) and g == w, f"{name}[{k}]: {g!r} != {w!r}"
            else:
                assert same(float(g), float(w)), f"{name}[{k}]: {g!r} != {w!r}"
    df = env.to_pandas()
    assert list(df.columns) == list(csv) and len(df) == n


def test_arrays_are_on_the_grid(solved):
    _, out, env = solved
    assert env.shape == (3, 4)
    np.testing.assert_array_equal(env.x, [6000.0, 10000.0, 14000.0, 18000.0])
    np.testing.assert_array_equal(env.y, [-6000.0, 0.0, 6000.0])
    # Row j is y[j], column i is x[i].
    csv = read_csv(out / "envelope.csv")
    for j, y in enumerate(env.y):
        for i, x in enumerate(env.x):
            k = j * 4 + i
            assert (csv["x"][k], csv["y"][k]) == (x, y)
            assert same(float(env.value[j, i]), float(csv["value"][k]))
            assert env.class_[j, i] == csv["class"][k]
            for m in range(7):
                assert same(float(env.s[j, i, m]), float(csv[f"s{m + 1}"][k]))
    for name in env.laws:
        assert env.law_times[name].shape == env.shape
        np.testing.assert_array_equal(env.law_times[name], env[f"law_{name}"])
    # No extremal: folds -1 and NaN terminal parameters; an extremal: S1..S7 finite.
    has = ~np.isnan(env.value)
    assert np.all(env.folds[~has] == -1) and np.all(env.folds[has] >= 0)
    assert np.all(np.isfinite(env.s[has])) and np.all(np.isnan(env.s[~has]))
    assert set(env.class_.ravel()) <= set(dogfight._envelope.CLASS_NAMES)


def test_summary_equals_the_cli_summary_but_the_timings(solved):
    _, out, env = solved
    cli = json.loads((out / "summary.json").read_text())
    py = dict(env.summary)
    assert py.pop("timings")["threads"] == 2
    cli.pop("timings")
    # The scenario's name is the path given.
    assert py.pop("scenario").endswith("scenario.toml")
    cli.pop("scenario")
    assert py == cli
    for c in dogfight._envelope.CLASS_NAMES:
        assert env.share(c) == cli["classes"][c]["share"]


def test_a_dict_and_the_thread_count_change_nothing(solved):
    path, _, env = solved
    a = dogfight.envelope(DICT, threads=1)
    b = env.columns()
    for name, col in a.columns().items():
        if col.dtype == object:
            assert list(col) == list(b[name]), name
        else:
            np.testing.assert_array_equal(col, b[name], err_msg=name)
    assert a.summary["scenario"] == "<dict>"


def test_bad_input_raises_the_cli_message(tmp_path, cli):
    cases = [
        (SCENARIO.replace("n = 4", "n = 0"), "envelope.x.n"),
        (SCENARIO.replace('laws = ["pseudo", "pure-pursuit"]', 'laws = ["nope"]'), "envelope.laws[0]"),
        (SCENARIO.replace("max_time = 20.0", "max_time = 20.0\nbogus = 1"), "bogus"),
    ]
    for k, (text, field) in enumerate(cases):
        path = tmp_path / f"bad{k}.toml"
        path.write_text(text)
        want = cli.error("envelope", "--scenario", str(path), "--out", str(tmp_path / "o"))
        assert field in want
        with pytest.raises(ValueError) as e:
            dogfight.envelope(str(path))
        assert isinstance(e.value, dogfight.Error)
        assert str(e.value) == want
    bad = json.loads(json.dumps(DICT))
    bad["envelope"]["x"]["n"] = 0
    with pytest.raises(dogfight.Error, match=r"envelope\.x\.n"):
        dogfight.envelope(bad)
    bad["envelope"]["x"]["n"] = object()
    with pytest.raises(dogfight.Error, match=r"envelope\.x\.n: cannot be written in TOML"):
        dogfight.envelope(bad)
    with pytest.raises(dogfight.Error, match="threads: must be at least 1"):
        dogfight.envelope(DICT, threads=0)
    with pytest.raises(dogfight.Error, match="scenario: must be a path"):
        dogfight.envelope(3.0)
    with pytest.raises(dogfight.Error, match="does-not-exist.toml"):
        dogfight.envelope(str(tmp_path / "does-not-exist.toml"))
