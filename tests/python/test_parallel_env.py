"""tocsim.ConsensusParallelEnv against PettingZoo's documented ParallelEnv contract (the API page
and the checks of pettingzoo.test.parallel_api_test, written out: pettingzoo is not installable
here), and its observations against the graph's closed form."""
import numpy as np
import pytest

import tocsim
from conftest import SIX

SHORT = {"duration": 0.05, "noise.speed_std": 0.001}


def env(**kw):
    return tocsim.ConsensusParallelEnv(SIX, set=SHORT, **kw)


def sampled(e):
    return {a: e.action_space(a).sample() for a in e.agents}


def test_agents_are_the_robots_and_reset_returns_observations_and_infos_per_agent():
    e = env()
    assert e.possible_agents == [f"robot_{i}" for i in range(6)]
    assert e.agents == [] and e.num_agents == 0 and e.max_num_agents == 6
    obs, infos = e.reset(seed=1)
    assert e.agents == e.possible_agents and e.num_agents == 6
    assert set(obs) == set(infos) == set(e.agents)
    for a in e.agents:
        assert obs[a].shape == e.observation_space(a).shape == (3, 2)
        assert e.observation_space(a).contains(obs[a])
        assert isinstance(infos[a], dict)
    # the spaces are the same objects on every call (the API's requirement)
    assert e.observation_space("robot_0") is e.observation_space("robot_0")
    assert e.action_space("robot_3") is e.action_space("robot_3")
    assert e.metadata["is_parallelizable"] and "name" in e.metadata


def test_step_returns_five_dicts_keyed_by_the_agents_that_acted():
    e = env()
    e.reset(seed=2)
    obs, rewards, terminations, truncations, infos = e.step(sampled(e))
    for d in (obs, rewards, terminations, truncations, infos):
        assert set(d) == set(e.possible_agents)
    for a in e.possible_agents:
        assert isinstance(rewards[a], float)
        assert isinstance(terminations[a], bool) and isinstance(truncations[a], bool)
        assert e.observation_space(a).contains(obs[a])


def test_observations_are_the_local_consensus_error_of_the_graph():
    # rows 1 + 2 summed over the team: -(H q - p q_r), with H = L + diag(p) from the world
    e = env()
    obs, _ = e.reset(seed=3)
    for _ in range(3):
        sim = e._env._sim
        q = np.array(sim.wheel_speeds)
        H = e.world.graph["H"]
        p = e.world.graph["pinned"].astype(float)
        expected = -(H @ q - p[:, None] * sim.reference[None, :])
        for i, a in enumerate(e.possible_agents):
            np.testing.assert_allclose(obs[a][0], q[i], rtol=0, atol=0)
            np.testing.assert_allclose(obs[a][1] + obs[a][2], expected[i], rtol=0, atol=1e-12)
            if not p[i]:
                assert np.all(obs[a][2] == 0.0)  # only a pinned robot sees the reference
        obs, *_ = e.step({a: np.zeros(2) for a in e.agents})


def test_actions_reach_each_robot_as_its_own_torques():
    e = env()
    e.reset(seed=0)
    before = e._env._sim.poses[:, 3].copy()
    push = {a: np.zeros(2) for a in e.agents}
    push["robot_4"] = np.full(2, e.world.tau_max)
    e.step(push)
    after = e._env._sim.poses[:, 3]
    # only robot 4 is pushed forward harder than a coasting robot would be
    gain = after - before
    assert np.argmax(gain) == 4


def test_the_episode_truncates_at_the_duration_and_agents_leave():
    e = env()
    e.reset(seed=0)
    steps = 0
    while e.agents:
        _, _, terminations, truncations, infos = e.step({a: np.zeros(2) for a in e.agents})
        steps += 1
    assert steps == e.world.ticks == 50
    assert all(truncations.values()) and not any(terminations.values())
    assert "summary" in infos["robot_0"]
    with pytest.raises(RuntimeError, match="reset"):
        e.step({})
    e.reset()
    assert e.agents == e.possible_agents


def test_a_converged_team_terminates_every_agent():
    e = tocsim.ConsensusParallelEnv(SIX, set={"noise.speed_std": 0.0})
    obs, _ = e.reset(seed=0)
    p = e.world.params
    C = np.array([[p["c1"], p["c2"]], [p["c2"], p["c1"]]])
    H = np.diag(e.world.graph["H"])
    while e.agents:
        # each agent's own proportional law on its local error (rows 1 + 2), a gain well under
        # the one that would overshoot in one tick, clamped by the loop
        actions = {a: 0.5 * (C @ (obs[a][1] + obs[a][2])) / (H[i] * e.world.dt)
                   for i, a in enumerate(e.possible_agents) if a in e.agents}
        obs, rewards, terminations, truncations, _ = e.step(actions)
    assert all(terminations.values())
    assert rewards["robot_0"] > -e.world.tol


def test_the_same_seed_gives_the_same_episode():
    runs = []
    for seed in (9, 9, 10):
        e = env()
        obs, _ = e.reset(seed=seed)
        seen = [np.stack([obs[a] for a in e.possible_agents])]
        for _ in range(5):
            obs, *_ = e.step({a: np.zeros(2) for a in e.agents})
            seen.append(np.stack([obs[a] for a in e.possible_agents]))
        runs.append(np.array(seen))
    np.testing.assert_array_equal(runs[0], runs[1])
    assert not np.array_equal(runs[0], runs[2])


def test_actions_for_the_wrong_agents_or_shape_are_refused():
    e = env()
    e.reset(seed=0)
    actions = {a: np.zeros(2) for a in e.agents}
    del actions["robot_2"]
    with pytest.raises(ValueError, match="robot_2"):
        e.step(actions)
    with pytest.raises(ValueError, match="robot_9"):
        e.step({**{a: np.zeros(2) for a in e.agents}, "robot_9": np.zeros(2)})
    with pytest.raises(ValueError, match="shape"):
        e.step({a: np.zeros(3) for a in e.agents})


def test_state_is_the_whole_teams_error():
    e = env()
    e.reset(seed=0)
    s = e.state()
    assert s.shape == e.state_space.shape == (6, 2)
    sim = e._env._sim
    np.testing.assert_array_equal(s, np.array(sim.wheel_speeds) - sim.reference)
    assert e.render() is None
