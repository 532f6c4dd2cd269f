"""tocsim.ConsensusEnv: the Gymnasium-style environment, with and without gymnasium."""
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import tocsim
from conftest import SIX

SHORT = {"duration": 0.4, "noise.speed_std": 0.001}


def proportional(env, obs):
    """A saturating P law on the observed errors: tau = -C e / (dt), clamped by the loop."""
    p = env.world.params
    C = np.array([[p["c1"], p["c2"]], [p["c2"], p["c1"]]])
    return -(C @ obs.T).T / env.world.dt


def test_episode_terminates_in_the_band_and_truncates_at_the_duration():
    env = tocsim.ConsensusEnv(SIX, set=SHORT)
    obs, info = env.reset(seed=3)
    assert obs.shape == env.observation_space.shape == (6, 2)
    rewards, terminated_at = [], None
    while True:
        obs, reward, terminated, truncated, info = env.step(proportional(env, obs))
        rewards.append(reward)
        if terminated and terminated_at is None:
            terminated_at = info["t"]
        if truncated:
            break
    # reward = -E/E0: starts near -1, ends near 0
    assert rewards[0] > -1.0 - 1e-12 and rewards[-1] > -env.world.tol
    assert terminated_at is not None and terminated_at < 0.4
    assert info["summary"]["convergence_time"] is not None
    assert info["summary"]["noise"]["seed"] == 3
    # one step per control tick: the last step's torques act over the last tick
    assert len(rewards) == env.world.ticks


def test_a_heterogeneous_team_gets_each_robots_bounds_and_normalised_observations():
    # robot 1's own limit, robot 2 on wheels 1.2 times the URDF's (README, "Heterogeneous teams")
    env = tocsim.ConsensusEnv(SIX, set={**SHORT, "duration": 1.5, "robots[1].tau_max": 0.015,
                                        "robots[2].wheel_radius_scale": 1.2})
    w = env.world
    assert env.action_space.high[1].tolist() == [0.015, 0.015]
    assert env.action_space.high[0].tolist() == [w.tau_max, w.tau_max]
    rho = [w.robot_params(i)["r"] / w.params["r"] for i in range(w.n_robots)]
    assert rho[2] == pytest.approx(1.2, rel=1e-15)
    obs, info = env.reset(seed=3)
    # E on the normalised speeds is the observation's largest entry (measured: noise 0.001 rad/s,
    # times rho, 6 sigma), as the loop measures it
    assert info["error"] == pytest.approx(np.abs(obs).max(), abs=6 * 0.001 * 1.2)
    # a P law on each robot's own C_i / rho_i reaches the band: the team agrees on (v, omega)
    C = []
    for i in range(w.n_robots):
        p = w.robot_params(i)
        C.append(np.array([[p["c1"], p["c2"]], [p["c2"], p["c1"]]]) / rho[i])
    terminated = False
    while not terminated:
        tau = np.stack([-(C[i] @ obs[i]) / w.dt for i in range(w.n_robots)])
        obs, _, terminated, truncated, info = env.step(tau)
        if truncated:
            break
    assert terminated, info["error"]


def test_reset_with_a_seed_repeats_the_noise():
    env = tocsim.ConsensusEnv(SIX, set=SHORT)
    runs = []
    for seed in (5, 5, 6):
        obs, _ = env.reset(seed=seed)
        seen = [obs]
        for _ in range(20):
            obs, *_ = env.step(np.zeros((6, 2)))
            seen.append(obs)
        runs.append(np.array(seen))
    np.testing.assert_array_equal(runs[0], runs[1])
    assert not np.array_equal(runs[0], runs[2])


def env_with_noise(**kw):
    return tocsim.ConsensusEnv(SIX, set={**SHORT, "duration": 0.05}, **kw)


def rollout(env, steps=10, **reset):
    obs, _ = env.reset(**reset)
    seen = [obs]
    for _ in range(steps):
        obs, *_ = env.step(np.zeros((6, 2)))
        seen.append(obs)
    return np.array(seen)


# Gymnasium's documented Env contract (gymnasium.Env.reset/step and the checks of
# gymnasium.utils.env_checker.check_env), written out since gymnasium is not installable here.

def test_reset_takes_seed_and_options_as_keywords_and_returns_obs_and_info():
    import inspect
    env = env_with_noise()
    params = inspect.signature(env.reset).parameters
    assert params["seed"].kind is inspect.Parameter.KEYWORD_ONLY and params["seed"].default is None
    assert params["options"].kind is inspect.Parameter.KEYWORD_ONLY
    obs, info = env.reset(seed=1, options={})
    assert isinstance(info, dict)
    assert obs.dtype == env.observation_space.dtype and obs.shape == env.observation_space.shape
    assert env.observation_space.contains(obs)


def test_reset_with_a_seed_seeds_np_random_as_gymnasium_does():
    env = env_with_noise()
    env.reset(seed=42)
    expected = np.random.Generator(np.random.PCG64(np.random.SeedSequence(42))).integers(0, 1000, 5)
    if not hasattr(env.np_random, "bit_generator"):  # pragma: no cover
        raise AssertionError("np_random is not a numpy Generator")
    env.reset(seed=42)
    # super().reset(seed) reseeds; the env then draws nothing from np_random when seeded
    np.testing.assert_array_equal(env.np_random.integers(0, 1000, 5), expected)


def test_same_seed_same_episode_and_unseeded_resets_differ_but_repeat_after_a_seed():
    a, b = env_with_noise(), env_with_noise()
    first_a, first_b = rollout(a, seed=7), rollout(b, seed=7)
    np.testing.assert_array_equal(first_a, first_b)
    second_a, second_b = rollout(a), rollout(b)  # unseeded: new noise drawn from np_random
    assert not np.array_equal(first_a, second_a)
    np.testing.assert_array_equal(second_a, second_b)
    third_a = rollout(a)
    assert not np.array_equal(second_a, third_a)


def test_step_returns_the_five_values_with_their_types():
    env = env_with_noise()
    env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert env.observation_space.contains(obs)
    assert isinstance(reward, float)
    assert isinstance(terminated, bool) and isinstance(truncated, bool)
    assert isinstance(info, dict)


def test_action_space_samples_within_its_bounds_and_repeats_with_its_seed():
    env = env_with_noise()
    space = env.action_space
    space.seed(3)
    draws = [space.sample() for _ in range(5)]
    for x in draws:
        assert space.contains(x) and x.shape == (6, 2) and x.dtype == np.float64
    assert np.all(np.abs(draws[0]) <= env.world.tau_max)
    space.seed(3)
    np.testing.assert_array_equal(space.sample(), draws[0])
    assert not space.contains(np.full((6, 2), 2 * env.world.tau_max))


def test_an_episode_is_ticks_steps_and_then_reset_is_required():
    env = env_with_noise()
    env.reset(seed=0)
    steps, truncated = 0, False
    while not truncated:
        _, _, _, truncated, info = env.step(np.zeros((6, 2)))
        steps += 1
    assert steps == env.world.ticks == 50
    assert abs(info["t"] - env.world.duration) < 1e-12
    assert info["summary"]["duration"] == env.world.duration
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros((6, 2)))
    env.reset()
    env.step(np.zeros((6, 2)))


def test_the_last_action_acts_on_the_last_tick():
    env = env_with_noise()
    env.reset(seed=0)
    for _ in range(env.world.ticks - 1):
        env.step(np.zeros((6, 2)))
    before = env._sim.poses[:, 3].copy()
    obs, *_ , info = env.step(np.full((6, 2), env.world.tau_max))
    # a full forward torque on both wheels for one tick raises every robot's speed
    assert np.all(env._sim.poses[:, 3] > before)


def test_render_modes_and_metadata():
    env = env_with_noise()
    assert env.render_mode is None and env.render() is None
    assert "render_fps" in env.metadata
    with pytest.raises(ValueError, match="render_mode"):
        tocsim.ConsensusEnv(SIX, render_mode="human")


def test_default_world_is_found_from_the_package_not_the_current_folder(tmp_path):
    code = ("import tocsim; e = tocsim.ConsensusEnv(set={'duration': 0.01}); "
            "print(e.world.name, e.world.n_robots)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=tmp_path, env=os.environ)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split()[1] == "6"
    assert tocsim.find_world("six_robots").name == "six_robots.yaml"
    with pytest.raises(FileNotFoundError, match="no such world"):
        tocsim.find_world("no_such_world")


def test_registers_with_gymnasium_when_it_is_installed(tmp_path):
    # a stand-in gymnasium with the three things tocsim uses: Env, spaces.Box, register/registry
    fake = tmp_path / "gymnasium"
    fake.mkdir()
    (fake / "__init__.py").write_text(textwrap.dedent("""
        from . import spaces
        import numpy as np
        registry = {}
        class Env:
            np_random = None
            def reset(self, *, seed=None, options=None):
                if seed is not None or self.np_random is None:
                    self.np_random = np.random.default_rng(seed)
        def register(id, entry_point):
            registry[id] = entry_point
    """))
    (fake / "spaces.py").write_text(textwrap.dedent("""
        class Box:
            def __init__(self, low, high, shape, dtype):
                self.low, self.high, self.shape, self.dtype = low, high, shape, dtype
    """))
    code = textwrap.dedent(f"""
        import gymnasium, tocsim
        assert gymnasium.registry == {{"tocsim/Consensus-v0": "tocsim.env:ConsensusEnv"}}
        env = tocsim.ConsensusEnv({str(SIX)!r}, set={{"duration": 0.01}})
        assert isinstance(env, gymnasium.Env)
        assert isinstance(env.action_space, gymnasium.spaces.Box)
        assert env.action_space.high == env.world.tau_max
        print("ok")
    """)
    path = os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")])
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={**os.environ, "PYTHONPATH": path})
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr
