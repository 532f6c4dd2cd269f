# SPDX-License-Identifier: Apache-2.0
"""ConsensusEnv: a tocsim world as a Gymnasium environment. It needs only numpy; when gymnasium
is installed it is a gymnasium.Env (with gymnasium.spaces.Box spaces) registered as
"tocsim/Consensus-v0", and without it the same class keeps Gymnasium's API: reset(seed=...)
seeds np_random, the spaces have sample(), seed() and contains()."""
import numpy as np

from . import _tocsim
from ._paths import find_world

try:  # optional: the class works the same without it
    import gymnasium as _gym
except ImportError:  # pragma: no cover - depends on the machine
    _gym = None

ENV_ID = "tocsim/Consensus-v0"
DEFAULT_WORLD = "six_robots.yaml"


class _Box:
    """A Box space when gymnasium is not there: bounds, shape, dtype, contains(), and sample()
    from its own seeded generator (seed() as gymnasium.spaces.Box)."""

    def __init__(self, low, high, shape, dtype=np.float64):
        self.dtype = np.dtype(dtype)
        self.shape = tuple(shape)
        self.low = np.full(self.shape, low, dtype=self.dtype)
        self.high = np.full(self.shape, high, dtype=self.dtype)
        self._np_random = None

    @property
    def np_random(self):
        if self._np_random is None:
            self.seed()
        return self._np_random

    def seed(self, seed=None):
        seq = np.random.SeedSequence(seed)
        self._np_random = np.random.Generator(np.random.PCG64(seq))
        return [seq.entropy]

    def sample(self, mask=None):
        """A uniform draw within the bounds (a normal draw along unbounded axes)."""
        bounded = np.isfinite(self.low) & np.isfinite(self.high)
        x = self.np_random.normal(size=self.shape)
        u = self.np_random.uniform(np.where(bounded, self.low, 0.0),
                                   np.where(bounded, self.high, 1.0), size=self.shape)
        return np.where(bounded, u, x).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return (x.shape == self.shape and np.can_cast(x.dtype, self.dtype)
                and bool(np.all(x >= self.low) and np.all(x <= self.high)))

    __contains__ = contains

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


class _Env:
    """What gymnasium.Env gives when gymnasium is not installed: np_random seeded by
    reset(seed=...), unwrapped, close(), and the attributes a wrapper reads."""

    metadata = {"render_modes": []}
    render_mode = None
    spec = None
    _np_random = None

    @property
    def np_random(self):
        if self._np_random is None:
            self._np_random = np.random.Generator(np.random.PCG64(np.random.SeedSequence()))
        return self._np_random

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self._np_random = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))

    @property
    def unwrapped(self):
        return self

    def close(self):
        pass


def _box(low, high, shape):
    if _gym is not None:
        return _gym.spaces.Box(low=low, high=high, shape=shape, dtype=np.float64)
    return _Box(low, high, shape)


class ConsensusEnv(_gym.Env if _gym is not None else _Env):
    """Drive a team to the leader's velocity: each step holds wheel torques on every robot for
    one control tick.

    observation: the measured wheel speeds minus each robot's reference (its slot's with a
    formation: Simulation.references), shape (n, 2) (rad/s), float64
      (with wheels that differ, each robot's speeds times its r_i / r: the speeds a law sees)
    action: torques (n, 2) [tauR, tauL] (N m); the loop clamps them to each robot's +-tau_max
    reward: -E/E0, E the largest wheel-speed error of the team (ALGORITHM.md section 5)
    terminated: E <= tol E0 (the team is in the convergence band)
    truncated: the world's duration is reached: an episode is world.ticks steps
    info: {"t", "error", "clamped"}, and "summary" (summary.json's fields) once truncated

    Seeding follows Gymnasium: reset(seed=s) seeds np_random and runs with noise.seed = s; an
    unseeded reset draws noise.seed from np_random, so the same seed gives the same episode and
    later unseeded resets give new noise. A world without noise is deterministic: every episode
    is then the same.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, world=None, engine=None, set=None, render_mode=None, width=640, height=360,
                 camera="follow"):
        """world: a world file (str or pathlib.Path) or a loaded World; default the package's
        six_robots.yaml (tocsim.find_world). set: overrides, as for load_world. engine: as for
        run. render_mode: None, or "rgb_array": render() returns the team now as a (height,
        width, 3) uint8 frame drawn by tocsim's renderer (camera "follow", "top" or "chase")."""
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode {render_mode!r} is not one of "
                             f"{self.metadata['render_modes']}")
        self.render_mode = render_mode
        if world is None:
            world = find_world(DEFAULT_WORLD)
        self._set = dict(set or {})
        if isinstance(world, _tocsim.World):
            self._path = world.file
            self.world = world if not self._set else _tocsim.load_world(self._path, set=self._set)
        else:
            self._path = str(world)
            self.world = _tocsim.load_world(self._path, set=self._set)
        self.engine = engine
        n = self.world.n_robots
        # each robot's own limit (a heterogeneous team: README, "Heterogeneous teams")
        limits = [self.world.robot_tau_max(i) for i in range(n)]
        # one bound for a team of one limit (the Box of every world before teams could differ)
        self._tau_max = (limits[0] if all(t == limits[0] for t in limits)
                         else np.array([[t, t] for t in limits], dtype=np.float64))
        self.observation_space = _box(-np.inf, np.inf, (n, 2))
        self.action_space = _box(-self._tau_max, self._tau_max, (n, 2))
        self._sim = None
        self._e0 = None
        self._frame_args = (width, height, camera)
        self._renderer = None
        self._last_tau = 0.0
        self._terminated = False

    def _observation(self):
        # the speeds a law sees: normalised (times r_i / r) when the wheels differ
        # against each robot's own reference (its slot's with a formation), as the reward's error
        return np.array(self._sim.wheel_speeds, dtype=np.float64) - self._sim.references

    def reset(self, *, seed=None, options=None):
        """Starts a new episode; see the class for seeding. options: unused (accepted, as the
        API requires)."""
        super().reset(seed=seed)
        # the run's noise: the seed itself when given (summary's noise.seed says it), else drawn
        # from np_random, so unseeded resets after a seeded one are new but reproducible
        noise_seed = int(seed) if seed is not None else int(self.np_random.integers(0, 2**63 - 1))
        world = _tocsim.load_world(self._path, set={**self._set, "noise.seed": noise_seed})
        self._sim = _tocsim.Simulation(world, engine=self.engine)
        self._e0 = self._sim.error
        self._last_tau, self._terminated = 0.0, False
        if self._renderer is not None:
            self._renderer.restart()
        return self._observation(), {"t": self._sim.t, "error": self._e0}

    def step(self, action):
        if self._sim is None:
            raise RuntimeError("call reset() before step()")
        if self._sim.done:
            raise RuntimeError("the episode is over (truncated): call reset()")
        action = np.asarray(action, dtype=np.float64)
        clamped = self._sim.step(action)
        self._last_tau = float(np.minimum(np.abs(action), self._tau_max).max(initial=0.0))
        info = {"t": self._sim.t, "clamped": clamped}
        truncated = self._sim.tick == self.world.ticks
        error = self._sim.error
        if truncated:
            # the final state is sensed: the run's last (logged, never applied) torques close it
            self._sim.step(np.zeros(self.action_space.shape))
            info["summary"] = self._sim.summary()
        info["error"] = error
        reward = -error / self._e0 if self._e0 > 0 else 0.0
        terminated = bool(error <= self.world.tol * self._e0)
        self._terminated = terminated
        obs = self._observation()
        return obs, float(reward), terminated, bool(truncated), info

    def render(self):
        """render_mode "rgb_array": the team now, (height, width, 3) uint8 RGB (HUD with t,
        max |tau| and the band); None without a render mode, as Gymnasium specifies."""
        if self.render_mode is None:
            return None
        if self._sim is None:
            raise RuntimeError("call reset() before render()")
        if self._renderer is None:
            from .render import Renderer
            width, height, camera = self._frame_args
            self._renderer = Renderer(self.world, width, height, camera)
        return self._renderer.simulation_frame(self._sim, self._last_tau, self._terminated)

    def close(self):
        self._sim = None
        self._renderer = None


def register_with_gymnasium():
    """Registers ConsensusEnv as "tocsim/Consensus-v0" when gymnasium is installed."""
    if _gym is None or ENV_ID in _gym.registry:
        return False
    _gym.register(id=ENV_ID, entry_point="tocsim.env:ConsensusEnv")
    return True
