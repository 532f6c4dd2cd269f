"""ConsensusEnv: a tocsim world as a Gymnasium-style environment. It needs only numpy; when
gymnasium is installed it is a gymnasium.Env (with Box spaces) registered as
"tocsim/Consensus-v0"."""
import numpy as np

from . import _tocsim

try:  # optional: the class works the same without it
    import gymnasium as _gym
except ImportError:  # pragma: no cover - depends on the machine
    _gym = None

ENV_ID = "tocsim/Consensus-v0"


class _Box:
    """The shape and bounds of a space, when gymnasium is not there to provide one."""

    def __init__(self, low, high, shape):
        self.low = np.full(shape, low)
        self.high = np.full(shape, high)
        self.shape = shape
        self.dtype = np.float64

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))


def _box(low, high, shape):
    if _gym is not None:
        return _gym.spaces.Box(low=low, high=high, shape=shape, dtype=np.float64)
    return _Box(low, high, shape)


class ConsensusEnv(*( (_gym.Env,) if _gym is not None else () )):
    """Drive a team to the leader's velocity: each step applies wheel torques to every robot.

    observation: the measured wheel speeds minus the reference, shape (n, 2) (rad/s)
    action: torques (n, 2) [tauR, tauL] (N m); the loop clamps them to +-tau_max
    reward: -E/E0, E the largest wheel-speed error of the team (ALGORITHM.md section 5)
    terminated: E <= tol E0 (the team is in the convergence band)
    truncated: the world's duration is reached
    info: {"t", "error", "clamped"}, and "summary" (summary.json's fields) once truncated
    """

    metadata = {"render_modes": []}

    def __init__(self, world="worlds/six_robots.yaml", engine=None, set=None):
        """world: a world file; set: its overrides, as for load_world; engine: as for run."""
        self._path, self._set = str(world), dict(set or {})
        self.world = _tocsim.load_world(self._path, set=self._set)
        self.engine = engine
        n, tau_max = self.world.n_robots, self.world.tau_max
        self.observation_space = _box(-np.inf, np.inf, (n, 2))
        self.action_space = _box(-tau_max, tau_max, (n, 2))
        self._sim = None
        self._e0 = None

    def _observation(self):
        return np.array(self._sim.wheel_speeds) - self._sim.reference

    def reset(self, seed=None, options=None):
        """Starts a new run; `seed` sets the world's noise seed (noise.seed)."""
        world = self.world
        if seed is not None:
            world = _tocsim.load_world(self._path, set={**self._set, "noise.seed": int(seed)})
        self._sim = _tocsim.Simulation(world, engine=self.engine)
        self._e0 = self._sim.error
        return self._observation(), {"t": self._sim.t, "error": self._e0}

    def step(self, action):
        if self._sim is None:
            raise RuntimeError("call reset() before step()")
        clamped = self._sim.step(action)
        info = {"t": self._sim.t, "clamped": clamped}
        if self._sim.done:
            # the last step logged the final state's torques: the run is over
            info["summary"] = self._sim.summary()
        error = self._sim.error
        info["error"] = error
        reward = -error / self._e0 if self._e0 > 0 else 0.0
        terminated = bool(error <= self.world.tol * self._e0)
        truncated = bool(self._sim.done)
        return self._observation(), reward, terminated, truncated, info


def register_with_gymnasium():
    """Registers ConsensusEnv as "tocsim/Consensus-v0" when gymnasium is installed."""
    if _gym is None or ENV_ID in _gym.registry:
        return False
    _gym.register(id=ENV_ID, entry_point="tocsim.env:ConsensusEnv")
    return True
