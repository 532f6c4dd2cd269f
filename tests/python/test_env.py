"""tocsim.ConsensusEnv: the Gymnasium-style environment, with and without gymnasium."""
import os
import subprocess
import sys
import textwrap

import numpy as np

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
    assert len(rewards) == env.world.ticks + 1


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


def test_registers_with_gymnasium_when_it_is_installed(tmp_path):
    # a stand-in gymnasium with the three things tocsim uses: Env, spaces.Box, register/registry
    fake = tmp_path / "gymnasium"
    fake.mkdir()
    (fake / "__init__.py").write_text(textwrap.dedent("""
        from . import spaces
        registry = {}
        class Env:
            pass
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
