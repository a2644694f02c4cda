"""The Python package (docs/python.md), under ctest `python`: small runs with their metrics checked,
both seats of the environment driven for a whole episode, a Python arbiter against the C++ one it
reproduces, determinism, bad input, load() on the committed reference, and the checks gymnasium's
env_checker makes (gymnasium itself is not in Debian bookworm)."""
import inspect
import math
import pathlib

import numpy as np
import pytest

import sabench
from sabench.pilots import ScriptedPilot as Pilot

ROOT = pathlib.Path(__file__).resolve().parents[2]
GRASP = {"task.objects": 1, "run.trials": 1, "render.enabled": False, "run.time_limit": 30}
SPRAY = {"operator.points": 30, "operator.rows": 2, "run.approach_cycles": 5, "render.enabled": False}

sabench.register_arbiter("py_direct", lambda x: x.g_H, meaning="direct control, in Python", assists=False)
sabench.register_arbiter("py_half", lambda x: 0.5 * x.g_H, meaning="half of g_H, in Python")
# As the environments' arbiter seat, which asks the task's policy (for its observation): the
# record's policy columns (confidence) are then filled as the seat's are.
sabench.register_arbiter("py_direct_seen", lambda x: x.g_H, meaning="direct control, asking the policy",
                         policy=["point"], assists=False)
sabench.register_arbiter("py_half_seen", lambda x: 0.5 * x.g_H, meaning="half of g_H, asking the policy",
                         policy=["point"])


@pytest.fixture(scope="module")
def grasp_direct():
    return sabench.run("grasp", dict(GRASP, mode="direct"), seed=1)


def test_run_grasp_metrics_and_record(grasp_direct):
    r = grasp_direct
    m = r.metrics
    assert m["experiment"] == "grasp" and m["mode"] == "direct"
    assert m["completed"] == 1, m["per_trial"][0]["stop_reason"]
    assert m["per_trial"][0]["objects_placed"] == 1
    assert r.out is None and r.failure == ""
    c = r.cycles
    assert len(c) > 50 and len(r.trials) == 1
    for col in ("k", "t_s", "h_x_m", "phi_x_m", "u_x_m", "setup_cpu_s", "placed"):
        assert col in c.columns
    assert list(c["k"]) == list(range(len(c)))
    # The record ends where the trial did: the last cycle has the object placed.
    assert c["placed"].iloc[-1] == 1
    assert abs(c["t_s"].iloc[-1] + 0.02 - m["completion_time_s"]["mean"]) < 1e-9


def test_python_arbiter_reproduces_direct(grasp_direct):
    r = sabench.run("grasp", dict(GRASP, mode="py_direct"), seed=1)
    assert r.metrics["cycles_digest"] == grasp_direct.metrics["cycles_digest"]
    s_cpp = sabench.run("spray", dict(SPRAY, mode="direct"))
    s_py = sabench.run("spray", dict(SPRAY, mode="py_direct"))
    assert s_py.metrics["cycles_digest"] == s_cpp.metrics["cycles_digest"]
    # A Python arbiter that is not direct control changes the trajectory.
    half = sabench.run("spray", dict(SPRAY, mode="py_half"))
    assert half.metrics["cycles_digest"] != s_cpp.metrics["cycles_digest"]
    assert np.allclose(half.cycles["u_x_m"], 0.5 * alpha_H_g(half.cycles))


def alpha_H_g(c):
    return c["h_x_m"] - c["phi_x_m"]  # g_H with alpha_H = 1 (the default)


def test_determinism_and_seed(grasp_direct, capfd):
    again = sabench.run("grasp", dict(GRASP, mode="direct"), seed=1)
    assert again.metrics["cycles_digest"] == grasp_direct.metrics["cycles_digest"]
    capfd.readouterr()
    other = sabench.run("grasp", dict(GRASP, mode="direct"), seed=2)
    assert other.metrics["cycles_digest"] != grasp_direct.metrics["cycles_digest"]
    assert capfd.readouterr().out == ""  # sabench.run is quiet by default (test_run_prints_with_progress)


def test_run_prints_with_progress(capfd):
    """progress=True prints the command line's trial lines (without, nothing: test_determinism_and_seed)."""
    capfd.readouterr()
    sabench.run("grasp", dict(GRASP, mode="direct", **{"run.time_limit": 0.2}), progress=True)
    assert capfd.readouterr().out.startswith("trial 1/1 (direct): time_limit, 0/1 placed")


def test_nested_config_is_the_dotted_key():
    a = sabench.run("spray", {"operator": {"points": 30, "rows": 2}, "run": {"approach_cycles": 5},
                              "render": {"enabled": False}})
    b = sabench.run("spray", SPRAY)
    assert a.metrics["cycles_digest"] == b.metrics["cycles_digest"]


def test_bad_input_names_the_key(tmp_path):
    with pytest.raises(sabench.InputError, match="task.objectz"):
        sabench.run("grasp", dict(GRASP, **{"task.objectz": 1}))
    with pytest.raises(ValueError, match="task.objects"):
        sabench.run("grasp", dict(GRASP, **{"task.objects": -3}))
    with pytest.raises(sabench.InputError, match="mode 'modulaton'|modulaton"):
        sabench.run("spray", dict(SPRAY, mode="modulaton"))
    with pytest.raises(sabench.InputError, match="experiment 'spary'"):
        sabench.run("spary", {})
    with pytest.raises(sabench.InputError, match=r"config\['task.order'\]"):
        sabench.run("grasp", {"task.order": [1, "red"]})
    out = tmp_path / "bad"
    with pytest.raises(sabench.InputError):
        sabench.run("spray", dict(SPRAY, **{"operator.points": "many"}), out=out)
    assert not out.exists()  # nothing half-written
    with pytest.raises(sabench.InputError, match="built-in"):
        sabench.register_arbiter("direct", lambda x: x.g_H)


def test_out_dir_keeps_the_files(tmp_path):
    r = sabench.run("spray", SPRAY, out=tmp_path / "run")
    assert (tmp_path / "run" / "metrics.json").is_file() and (tmp_path / "run" / "cycles.csv").is_file()
    assert len(r.cycles) == len((tmp_path / "run" / "cycles.csv").read_text().splitlines()) - 1


def run_episode(env, policy, seed):
    obs, info = env.reset(seed=seed)
    total, n, trace = 0.0, 0, [obs]
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += reward
        n += 1
        trace.append(obs)
        if terminated or truncated:
            return total, n, info, np.array(trace), terminated


def test_operator_seat_scripted_pilot_places_the_object():
    env = sabench.GraspEnv("operator", dict(GRASP, mode="direct"))
    total, n, info, trace, terminated = run_episode(env, Pilot(env), seed=1)
    res = env.result()
    assert terminated and info["stop_reason"] == "completed", info
    assert res["objects_placed"] == 1
    assert total == res["objects_placed"] - res["collisions"]
    assert len(env.record()) == n == info["cycle"]
    assert all(env.observation_space.contains(o) for o in trace)


def test_operator_seat_through_a_python_arbiter():
    # The arbiter runs on the episode's thread, the pilot on Python's: half of g_H is slower.
    env = sabench.GraspEnv("operator", dict(GRASP, mode="py_half"))
    total, n, info, _, terminated = run_episode(env, Pilot(env), seed=1)
    rec = env.record()
    assert np.allclose(rec["u_x_m"], 0.5 * (rec["h_x_m"] - rec["phi_x_m"]))
    assert n == len(rec)


def test_arbiter_seat_copilot_matches_direct(grasp_direct):
    env = sabench.GraspEnv("arbiter", dict(GRASP, mode="direct"))
    i = {name: j for j, name in enumerate(env.observation_names)}
    # u_t = h_t - phi_t: direct control, so the trial is the direct-control run's.
    total, n, info, trace, terminated = run_episode(env, lambda o: o[3:6] - o[0:3], seed=1)
    assert terminated and env.result()["objects_placed"] == 1
    rec, ref = env.record(), grasp_direct.cycles
    assert len(rec) == len(ref)
    for col in ("phi_x_m", "phi_y_m", "phi_z_m", "h_z_m", "u_x_m"):
        assert np.array_equal(rec[col].to_numpy(), ref[col].to_numpy()), col
    # The seat's observation carries the task's policy (kPolicyPoint) and its prediction.
    assert np.isfinite(trace[:, i["policy_step_x"]]).all() and (trace[:, i["goal"]] >= 0).any()


@pytest.fixture(scope="module")
def spray_direct_seen():
    return sabench.run("spray", dict(SPRAY, mode="py_direct_seen"))


def test_spray_arbiter_seat_u_h_minus_phi_is_direct_control(spray_direct_seen):
    """u_t = h_t - phi_t from the arbiter's seat is direct control: the run's trajectory cycle for
    cycle (the cycles_digest of direct control asking the policy, as the seat does), and the reward
    sums to the job's useful share minus its overspray."""
    ref = sabench.run("spray", dict(SPRAY, mode="direct"))
    seen = spray_direct_seen
    env = sabench.SprayEnv("arbiter", SPRAY)
    i = {name: j for j, name in enumerate(env.observation_names)}
    total, n, info, trace, terminated = run_episode(env, lambda o: o[3:6] - o[0:3], seed=1)
    res = env.result()
    assert terminated and info["stop_reason"] == "input_ended"
    assert res["cycles_digest"] == seen.metrics["cycles_digest"]
    rec = env.record()
    assert n == len(rec) == len(ref.cycles) == env.approach_cycles + env.points
    for col in rec.columns:  # direct control's own run: all but the policy's confidence and the clocks
        if col != "confidence" and not col.endswith(("wall_s", "cpu_s")):
            assert np.array_equal(rec[col].to_numpy(), ref.cycles[col].to_numpy()), col
    assert res["coverage"] == ref.metrics["coverage"]
    cov = ref.metrics["coverage"]
    assert info["coverage"] == cov["coverage"] and math.isclose(info["overspray"], cov["overspray"], rel_tol=1e-9)
    assert math.isclose(total, info["useful"] - cov["overspray"], rel_tol=1e-9, abs_tol=1e-12)
    assert 0 < info["useful"] <= 1 and info["coverage"] > 0.3
    # The spray is off during the approach; e_{0:t} grows by a point a spraying cycle after history.delay.
    assert not trace[:env.approach_cycles, i["spray"]].any() and trace[env.approach_cycles:-1, i["spray"]].all()
    assert len(env.history()) == trace[-2, i["e_count"]] and trace[-2, i["e_count"]] > 0
    assert np.isfinite(trace[:, i["policy_step_x"]]).all() and (trace[:, i["confidence"]] > 0).any()
    # The standoff in the observation is the record's.
    assert np.allclose(trace[:-1, i["standoff_m"]], env.record()["standoff_m"])


def test_spray_arbiter_seat_acts(spray_direct_seen):
    """An arbiter-seat u_t that is not direct control changes the job: half of g_H lags the raster."""
    env = sabench.SprayEnv("arbiter", SPRAY)
    _, _, _, _, terminated = run_episode(env, lambda o: 0.5 * (o[3:6] - o[0:3]), seed=1)
    ref = sabench.run("spray", dict(SPRAY, mode="py_half_seen"))
    assert terminated and env.result()["cycles_digest"] == ref.metrics["cycles_digest"]
    assert env.result()["cycles_digest"] != spray_direct_seen.metrics["cycles_digest"]


def test_env_checker_conventions():
    """What gymnasium.utils.env_checker.check_env checks, without gymnasium (not in Debian bookworm)."""
    envs = [lambda seat=seat: sabench.GraspEnv(seat, dict(GRASP, **{"run.time_limit": 0.4}))
            for seat in ("operator", "arbiter")]
    envs.append(lambda: sabench.SprayEnv("arbiter", dict(SPRAY, **{"operator.points": 10})))
    for make in envs:
        env = make()
        seat = env.seat
        sig = inspect.signature(env.reset)
        assert "seed" in sig.parameters and "options" in sig.parameters
        for space in (env.observation_space, env.action_space):
            assert space.dtype == np.float64 and space.low.shape == space.high.shape == space.shape
            assert np.all(space.low <= space.high)
        assert len(env.observation_names) == env.observation_space.shape[0]
        obs, info = env.reset(seed=5)
        assert isinstance(info, dict) and isinstance(obs, np.ndarray) and obs.dtype == np.float64
        assert env.observation_space.contains(obs)
        # Seed determinism: the same seed and actions, the same trajectory; sampled actions accepted.
        runs = []
        for _ in range(2):
            obs, _ = env.reset(seed=5)
            traj = [obs]
            while True:
                out = env.step(env.action_space.sample())
                assert len(out) == 5
                obs, reward, terminated, truncated, info = out
                assert isinstance(reward, float) and math.isfinite(reward)
                assert isinstance(terminated, bool) and isinstance(truncated, bool) and isinstance(info, dict)
                assert env.observation_space.contains(obs), (seat, obs)
                traj.append(obs)
                if terminated or truncated:
                    break
            runs.append(np.array(traj))
        if isinstance(env, sabench.GraspEnv):
            assert truncated and info["stop_reason"] == "time_limit"
        else:  # the raster's end
            assert terminated and info["stop_reason"] == "input_ended"
        assert runs[0].shape == runs[1].shape and np.array_equal(runs[0], runs[1])
        with pytest.raises(sabench.InputError, match="ended"):
            env.step(env.action_space.sample())
        obs2, info2 = env.reset()  # seed=None: the next seed
        assert info2["cycle"] == 0 and info2["t"] == 0 and "stop_reason" not in info2
        assert env.observation_space.contains(obs2)
        env.reset(seed=5)
        env.step(env.action_space.sample())
        env.reset(seed=6)  # mid-episode: the running one is dropped
        env.close()


def test_env_bad_input():
    with pytest.raises(sabench.InputError, match="seat"):
        sabench.GraspEnv("pilot", GRASP)
    with pytest.raises(sabench.InputError, match="task.objectz"):
        sabench.GraspEnv("operator", {"task.objectz": 1})
    env = sabench.GraspEnv("operator", GRASP)
    env.reset(seed=1)
    with pytest.raises(sabench.InputError, match="expected 4"):
        env.step([0, 0, 0])
    with pytest.raises(sabench.InputError, match="operator.pointz"):
        sabench.SprayEnv("arbiter", dict(SPRAY, **{"operator.pointz": 3}))
    with pytest.raises(sabench.InputError, match="seat 'operator': expected arbiter"):
        sabench.SprayEnv("operator", SPRAY)
    spray = sabench.SprayEnv("arbiter", SPRAY)
    with pytest.raises(sabench.InputError, match="reset first"):
        spray.step([0, 0, 0])
    spray.reset(seed=1)
    with pytest.raises(sabench.InputError, match="not finite"):
        spray.step([0, float("nan"), 0])


def test_load_committed_reference():
    s = sabench.load(ROOT / "results" / "fig6")
    assert len(s.runs) == s.summary["runs"]["total"] == 24
    assert sorted(set(s.runs["mode"])) == sorted(set(s.groups["mode"]))
    assert len(s.groups) == len(s.summary["groups"])
    g = s.summary["groups"][0]
    metric = next(iter(g["metrics"]))
    assert s.groups[f"{metric}.mean"].iloc[0] == g["metrics"][metric]["mean"]
    assert sabench.load(ROOT / "results" / "fig6" / "runs.csv").path == s.path
    with pytest.raises(FileNotFoundError):
        sabench.load(ROOT / "scenes")


def test_python_arbiter_errors():
    sabench.register_arbiter("py_bad", lambda x: [1.0, 2.0])
    with pytest.raises(sabench.InputError, match="arbiter 'py_bad'.*three numbers"):
        sabench.run("spray", dict(SPRAY, mode="py_bad"))

    def boom(x):
        raise ZeroDivisionError("in the arbiter")

    sabench.register_arbiter("py_boom", boom)
    with pytest.raises(ZeroDivisionError):
        sabench.run("spray", dict(SPRAY, mode="py_boom"))
    # On the environment's episode thread: raised by step, and the episode has ended.
    env = sabench.GraspEnv("operator", dict(GRASP, mode="py_boom"))
    with pytest.raises(ZeroDivisionError):
        env.reset(seed=1)
        env.step(env.action_space.sample())
    with pytest.raises(sabench.InputError, match="ended"):
        env.step(env.action_space.sample())
