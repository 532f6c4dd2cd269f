# SPDX-License-Identifier: Apache-2.0
"""ConsensusParallelEnv: a tocsim world as a multi-agent environment whose agents are the robots,
in the shape of PettingZoo's ParallelEnv API (every agent acts at once each step). It needs only
numpy; when pettingzoo is installed it is a pettingzoo.ParallelEnv, and without it the class keeps
the same API (pettingzoo is not a dependency)."""
import numpy as np

from .env import ConsensusEnv, _box

try:  # optional: the class works the same without it
    from pettingzoo import ParallelEnv as _ParallelEnv
except ImportError:  # pragma: no cover - depends on the machine
    _ParallelEnv = object


class ConsensusParallelEnv(_ParallelEnv):
    """Robot i is agent "robot_i". Each step every live agent gives its wheel torques for one
    control tick, and sees only what the paper's distributed law may see (its own wheel speeds and
    what its neighbours send it; the reference only if it is pinned):

    observation (3, 2) float64 (rad/s), rows [wR, wL]:
      0: q_i, its own measured wheel speeds
      1: sum over the robots j it receives from of (q_j - q_i)
      2: q_i* - q_i if robot i is pinned (sees the reference; q_i* = q_r without a formation),
         else zeros
    so rows 1 + 2 are the local consensus error -(H q - p q_r)_i (ALGORITHM.md section 2).
    action (2,) [tauR, tauL] (N m), clamped by the loop to +-tau_max.
    reward: the team's -E/E0, the same for every agent (a cooperative task).
    terminations: every agent once E <= tol E0 (the team is in the convergence band);
    truncations: every agent at the world's duration. Agents that are done leave `agents`.
    infos: {"t", "error", "clamped"}, and "summary" once truncated.
    state(): the true wheel-speed errors q - q_r of the whole team, (n, 2).

    Seeding, engines, overrides and the default world are those of ConsensusEnv (it runs one).
    """

    metadata = {"name": "tocsim_consensus_v0", "render_modes": ["rgb_array"],
                "is_parallelizable": True, "render_fps": 30}

    def __init__(self, world=None, engine=None, set=None, render_mode=None, **frame):
        """As ConsensusEnv's (render_mode "rgb_array", width, height, camera)."""
        self._env = ConsensusEnv(world, engine=engine, set=set, render_mode=render_mode, **frame)
        self.render_mode = self._env.render_mode
        self.world = self._env.world
        n = self.world.n_robots
        self.possible_agents = [f"robot_{i}" for i in range(n)]
        self.agents = []
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        self._observation_spaces = {a: _box(-np.inf, np.inf, (3, 2)) for a in self.possible_agents}
        # each robot's own limit (a heterogeneous team)
        self._action_spaces = {a: _box(-self.world.robot_tau_max(i), self.world.robot_tau_max(i), (2,))
                               for i, a in enumerate(self.possible_agents)}
        self.state_space = _box(-np.inf, np.inf, (n, 2))
        graph = self.world.graph
        self._edges = np.asarray(graph["edges"], dtype=int).reshape(-1, 2)
        self._pinned = np.asarray(graph["pinned"], dtype=bool)

    def observation_space(self, agent):
        return self._observation_spaces[agent]

    def action_space(self, agent):
        return self._action_spaces[agent]

    @property
    def num_agents(self):
        return len(self.agents)

    @property
    def max_num_agents(self):
        return len(self.possible_agents)

    def _observations(self):
        sim = self._env._sim
        # the speeds a law sees (normalised, times r_i / r, when the wheels differ)
        q = np.array(sim.wheel_speeds, dtype=np.float64)
        received = np.zeros_like(q)
        # edge [i, j]: j receives i (summed in edge order, as a loop over the edges would)
        np.add.at(received, self._edges[:, 1], q[self._edges[:, 0]] - q[self._edges[:, 1]])
        reference = np.where(self._pinned[:, None], sim.references - q, 0.0)
        obs = np.stack([q, received, reference], axis=1)
        return {a: obs[self._index[a]] for a in self.agents}

    def reset(self, seed=None, options=None):
        """Starts an episode with every robot an agent; returns (observations, infos)."""
        _, info = self._env.reset(seed=seed, options=options)
        self.agents = list(self.possible_agents)
        return self._observations(), {a: dict(info) for a in self.agents}

    def step(self, actions):
        """actions: {agent: (2,) torques} for every live agent. Returns (observations, rewards,
        terminations, truncations, infos), each keyed by the agents that acted."""
        if not self.agents:
            raise RuntimeError("every agent is done: call reset()")
        acting = list(self.agents)
        missing = [a for a in acting if a not in actions]
        extra = [a for a in actions if a not in self._index or a not in acting]
        if missing or extra:
            raise ValueError(f"step: actions must be given for exactly the live agents; missing "
                             f"{missing}, not live {extra}")
        tau = np.zeros((self.max_num_agents, 2))
        for a in acting:
            act = np.asarray(actions[a], dtype=np.float64)
            if act.shape != (2,):
                raise ValueError(f"step: the action of {a} has shape {act.shape}, expected (2,)")
            tau[self._index[a]] = act
        _, reward, terminated, truncated, info = self._env.step(tau)
        obs = self._observations()
        rewards = {a: reward for a in acting}
        terminations = {a: terminated for a in acting}
        truncations = {a: truncated for a in acting}
        infos = {a: dict(info) for a in acting}
        if terminated or truncated:
            self.agents = []
        return obs, rewards, terminations, truncations, infos

    def state(self):
        sim = self._env._sim
        return np.array(sim.wheel_speeds, dtype=np.float64) - sim.references

    def render(self):
        """As ConsensusEnv.render: a (height, width, 3) uint8 frame with "rgb_array", else None."""
        return self._env.render()

    def close(self):
        self._env.close()
        self.agents = []
