"""The Gymnasium and PettingZoo environments (issue 15's must-holds on environments)."""

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import dogfight
import dogfight.envs

ID = "dogfight/PursuitEvasion-v0"


@pytest.mark.parametrize("opponent", ["pseudo", "pure-pursuit", "app-b"])
@pytest.mark.parametrize("agent", ["evader", "pursuer"])
def test_check_env_passes(agent, opponent):
    env = gym.make(ID, agent=agent, opponent=opponent, render_mode="ansi")
    check_env(env.unwrapped, skip_render_check=False)
    env.close()


def test_check_env_passes_with_the_optimal_opponent():
    env = gym.make(ID, agent="evader", opponent="optimal", max_time=10.0)
    check_env(env.unwrapped)


def test_parallel_api_test_passes():
    from pettingzoo.test import parallel_api_test

    parallel_api_test(dogfight.envs.parallel_env(max_time=5.0), num_cycles=200)


def test_parallel_rewards_are_zero_sum_and_time_to_capture():
    env = dogfight.envs.parallel_env()
    obs, infos = env.reset(seed=3)
    assert set(obs) == {"pursuer", "evader"} and infos["evader"]["value"] > 0
    total = 0.0
    while env.agents:
        _, rew, term, trunc, info = env.step({a: np.zeros(2, np.float32) for a in env.agents})
        assert rew["pursuer"] == -rew["evader"]
        total += rew["evader"]
    assert info["evader"]["t"] == pytest.approx(total, abs=1e-9)


def _episodes(step, reset, n_steps, actions):
    """(observation, reward, terminated, truncated) of n_steps of play."""
    out = []
    obs, _ = reset()
    out.append(obs.copy())
    for k in range(n_steps):
        o, r, te, tr, _ = step(actions[k])
        out.append((o.copy(), r, te, tr))
        if te or tr:
            obs, _ = reset()
            out.append(obs.copy())
    return out


def test_same_seed_same_episodes_in_single_and_vector_env():
    rng = np.random.default_rng(0)
    n, steps, seed = 3, 120, 17
    acts = rng.uniform(-1, 1, size=(steps, n, 2)).astype(np.float32)
    venv = gym.make_vec(ID, num_envs=n, vectorization_mode="vector_entry_point", max_time=4.0)
    assert isinstance(venv.unwrapped, dogfight.envs.PursuitEvasionVectorEnv)
    vobs, vinfo = venv.reset(seed=seed)
    vtrace = [(vobs.copy(), vinfo["value"].copy())]
    for k in range(steps):
        o, r, te, tr, info = venv.step(acts[k])
        vtrace.append((o.copy(), r.copy(), te.copy(), tr.copy()))
    for j in range(n):
        env = gym.make(ID, max_time=4.0)
        obs, info = env.reset(seed=seed + j)
        assert obs.tobytes() == vtrace[0][0][j].tobytes()
        assert info["value"] == vtrace[0][1][j]
        done = False
        episodes = 0
        for k in range(steps):
            vo, vr, vte, vtr = vtrace[k + 1]
            if done:  # the vector env's next-step autoreset: reset obs, reward 0
                obs, _ = env.reset()
                assert vo[j].tobytes() == obs.tobytes()
                assert vr[j] == 0.0 and not vte[j] and not vtr[j]
                done = False
                episodes += 1
                continue
            o, r, te, tr, _ = env.step(acts[k, j])
            assert vo[j].tobytes() == o.tobytes(), (j, k)
            assert vr[j] == r and vte[j] == te and vtr[j] == tr, (j, k)
            done = te or tr
        assert episodes >= 1, "no autoreset happened: lengthen the test"


def test_vector_env_infos_follow_the_gymnasium_convention():
    venv = gym.make_vec(ID, num_envs=4, vectorization_mode="vector_entry_point", max_time=3.0)
    _, info = venv.reset(seed=0)
    assert info["_value"].all() and (info["value"] > 0).all()
    seen_end = seen_reset = False
    for _ in range(80):
        _, _, te, tr, info = venv.step(venv.action_space.sample())
        if "_outcome" in info:
            seen_end = True
            assert (info["_outcome"] == (te | tr)).all()
        if "_value" in info:
            seen_reset = True
    assert seen_end and seen_reset


@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4])
def test_replaying_the_extremal_against_optimal_is_captured_at_the_value(seed):
    dt = 0.1
    env = gym.make(ID, agent="evader", opponent="optimal", control_dt=dt)
    _, info = env.reset(seed=seed)
    value = info["value"]
    assert 2.0 <= value <= 8.0
    t, done = 0.0, False
    while not done:
        # the open-loop control at the middle of the interval (held over it)
        _, _, te, tr, end = env.step(env.unwrapped.minimax_action(t + dt / 2))
        t += dt
        done = te or tr
    assert te and end["outcome"] == "captured"
    assert abs(end["capture_time"] - value) < 0.02, (end["capture_time"], value)


def test_the_pursuer_replaying_its_extremal_against_optimal_captures_at_the_value():
    dt = 0.1
    env = gym.make(ID, agent="pursuer", opponent="optimal", control_dt=dt)
    _, info = env.reset(seed=5)
    t, done = 0.0, False
    while not done:
        _, _, te, tr, end = env.step(env.unwrapped.minimax_action(t + dt / 2))
        t += dt
        done = te or tr
    assert abs(end["capture_time"] - info["value"]) < 0.02


def test_a_value_start_is_the_shooters_extremal():
    env = gym.make(ID)
    _, info = env.reset(seed=8)
    rows, _ = env.unwrapped._batch.flights(0)
    initial = {p: {k: float(rows[i][c]) for k, c in zip(("x", "y", "z", "v", "gamma", "chi"), (0, 1, 2, 6, 7, 8))}
               for i, p in enumerate(("pursuer", "evader"))}
    sol = dogfight.solve(initial)
    assert sol.converged and sol.folds == 0
    assert sol.duration == pytest.approx(info["value"], abs=1e-6)
    np.testing.assert_allclose(sol.terminal, info["terminal"], atol=1e-6)


def test_render_ansi_and_acmi_recording(tmp_path):
    env = gym.make(ID, render_mode="ansi", acmi_path=str(tmp_path / "ep{episode}.acmi"), max_time=3.0)
    env.reset(seed=1)
    line = env.render()
    assert line.startswith("t ") and "range" in line and "\n" not in line
    done = False
    while not done:
        _, _, te, tr, _ = env.step(np.zeros(2))
        done = te or tr
    text = (tmp_path / "ep0.acmi").read_text()
    assert text.startswith("FileType=text/acmi/tacview") and "Evader" in text


def test_fixed_starts_from_a_backward_result_carry_its_value():
    path = dogfight.backward(dogfight.THESIS_RUNS[0], 5.0)
    env = gym.make(ID, start=path, opponent="open-loop")
    _, info = env.reset(seed=0)
    assert info["value"] == path.duration
    np.testing.assert_array_equal(info["terminal"], path.terminal)
    env2 = gym.make(ID, start=path.json()["start"])
    _, info2 = env2.reset(seed=0)
    assert math.isnan(info2["value"])


@pytest.mark.parametrize("kwargs, field", [
    ({"opponent": "nonsense"}, "opponent: unknown strategy 'nonsense'"),
    ({"opponent": "escape"}, "opponent: strategy 'escape' does not fit the standard model"),
    ({"agent": "wingman"}, "agent: unknown agent 'wingman'"),
    ({"control_dt": float("nan")}, "control_dt: must be a finite number"),
    ({"max_time": -1.0}, "max_time: must be positive"),
    ({"clmax": 0.0}, "pursuer.cl_max: must be positive"),
    ({"durations": (5.0, 2.0)}, "durations: min 5 is greater than max 2"),
    ({"render_mode": "human"}, "render_mode: unknown render mode"),
    ({"start": "anywhere"}, "start: unknown start 'anywhere'"),
    ({"start": {"pursuer": {"x": 0}}}, "initial.pursuer.y: missing"),
])
def test_bad_environment_arguments_raise_naming_them(kwargs, field):
    with pytest.raises(ValueError) as e:
        gym.make(ID, **kwargs)
    assert str(e.value).startswith(field), str(e.value)
    assert isinstance(e.value, dogfight.Error)


def test_bad_actions_and_seeds_raise_naming_them():
    env = gym.make(ID)
    with pytest.raises(dogfight.Error, match="^step: call reset before step"):
        env.unwrapped.step(np.zeros(2))
    env.reset(seed=0)
    with pytest.raises(dogfight.Error, match="^action: must be finite numbers, got NaN"):
        env.step(np.array([np.nan, 0.0]))
    with pytest.raises(dogfight.Error, match="^action: must be two numbers"):
        env.step(np.zeros(3))
    with pytest.raises(dogfight.Error, match="^seed: must be an integer"):
        env.reset(seed=-1)
    venv = gym.make_vec(ID, num_envs=2, vectorization_mode="vector_entry_point")
    venv.reset(seed=0)
    with pytest.raises(dogfight.Error, match=r"^action: must have shape \(2, 1, 2\)"):
        venv.step(np.zeros((3, 2)))
    with pytest.raises(dogfight.Error, match="^action: must be finite numbers, got inf"):
        venv.step(np.array([[0.0, np.inf], [0.0, 0.0]]))


def test_vector_env_results_do_not_depend_on_the_thread_count():
    n = 40  # above the size from which a call runs in parallel
    acts = np.random.default_rng(1).uniform(-1, 1, size=(60, n, 2)).astype(np.float32)
    runs = []
    for threads in (1, 2):
        venv = dogfight.envs.PursuitEvasionVectorEnv(num_envs=n, max_time=3.0, threads=threads)
        obs, _ = venv.reset(seed=123)
        trace = [obs.copy()]
        for a in acts:
            o, r, te, tr, _ = venv.step(a)
            trace.append(np.concatenate([o.ravel(), r, te, tr]))
        runs.append(trace)
    for a, b in zip(*runs):
        assert a.tobytes() == b.tobytes()
    # and engagement 39 is a single env seeded 123 + 39
    env = gym.make(ID, max_time=3.0)
    obs, _ = env.reset(seed=123 + 39)
    assert obs.tobytes() == runs[0][0][39].tobytes()
    o, *_ = env.step(acts[0, 39])
    assert o.astype(np.float64).tobytes() == runs[0][1][: n * 15].reshape(n, 15)[39].tobytes()
