# SPDX-License-Identifier: Apache-2.0
"""tocsim from Python: load worlds, run them, step them from a loop, read run folders.

    import tocsim
    w = tocsim.load_world("worlds/six_robots.yaml", set={"tau_max": 0.05})
    r = tocsim.run(w, law="timeopt")          # nothing written unless out="DIR"
    r.summary["convergence_time"], r.trace["wR"].shape   # (ticks + 1, n_robots)

Arrays are numpy float64 in SI units; wheel pairs are [right, left] as in trace.csv.
"""
import inspect

import json
import os

import numpy as np

from ._tocsim import World, SimulationError, WorldError, __version__
from . import _tocsim
from ._paths import data_dir, find_world
from .env import ConsensusEnv, register_with_gymnasium
from .parallel_env import ConsensusParallelEnv
from .render import Renderer, render, render_run

__all__ = ["World", "Simulation", "Run", "WorldError", "SimulationError", "ConsensusEnv",
           "ConsensusParallelEnv", "Renderer", "render", "render_run",
           "load_world", "parse_world", "run", "rollout", "read_run", "data_dir", "find_world",
           "__version__"]


def load_world(source, set=None, base="."):
    """A checked World from a world file (str or pathlib.Path) or a dict with a world file's
    keys. set={'tau_max': 0.05, 'graph.topology': 'ring'} overrides keys before the world is
    checked. For a dict, a relative `robot` path is relative to `base`, and errors name
    "<dict>" and the line of the key in the dict written out as YAML (one key a line).
    Raises WorldError (str(): "file:line: error: key: what is wrong"; .file, .line, .key)."""
    if isinstance(source, dict):
        # JSON is YAML; indented, each key sits on its own line for the error's line number
        return _tocsim.parse_world(json.dumps(source, indent=1), os.path.join(base, "<dict>"),
                                   set=set)
    return _tocsim.load_world(source, set=set)


def parse_world(text, set=None, base=".", name="<string>"):
    """A checked World from YAML text as a world file holds. Errors name `name` and the line in
    `text` ("<string>:3: error: tau_max: ..."); a relative `robot` path is relative to `base`.
    Raises WorldError."""
    return _tocsim.parse_world(text, os.path.join(base, name), set=set)


class Run:
    """A finished run: summary (summary.json as a dict) and trace (trace.csv's columns, each an
    array of shape (samples, n_robots); samples = ticks + 1 with log_every 1)."""

    def __init__(self, summary, trace):
        self.summary = summary
        self.trace = trace

    def __repr__(self):
        s = self.summary
        return (f"<tocsim.Run '{s['world']}' {s['law']} on {s['engine']}: "
                f"t_c = {s['convergence_time']} s>")


# what a controller may take as keyword arguments besides (t, q, q_r)
_POSE_KEYWORDS = ("pose", "q_ref", "qdot_ref", "leader")


def _controller_keywords(controller):
    """The names of _POSE_KEYWORDS that `controller` accepts as keyword arguments (all of them
    with **kwargs); none for a plain f(t, q, q_r) or a callable without a signature."""
    try:
        params = inspect.signature(controller).parameters.values()
    except (TypeError, ValueError):
        return []
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params):
        return list(_POSE_KEYWORDS)
    names = {p.name for p in params
             if p.kind in (inspect.Parameter.POSITIONAL_OR_KEYWORD, inspect.Parameter.KEYWORD_ONLY)}
    return [k for k in _POSE_KEYWORDS if k in names]


def run(world, law=None, engine=None, out=None, controller=None, trace=True):
    """Runs `world` to its duration and returns a Run.

    world: a World (load_world, parse_world).
    law: a built-in law ("consensus", "timeopt", "timeopt-local", "relay") instead of the
        world's.
    engine: "ideal" or "bullet" instead of the world's.
    out: a run folder to write (as `tocsim run --out`); None: nothing is written.
    controller: a Python law called every tick as controller(t, q, q_r) with q (n, 2) the
        measured wheel speeds and q_r (2,) the reference; it returns torques (n, 2) [tauR, tauL]
        (N m), or (torques, alpha) with alpha (n,) for the trace. The loop clamps to +-tau_max.
        A wrong shape or a NaN raises SimulationError naming the tick (and robot); an exception
        of its own propagates. Nothing is written when the run fails.
        A controller that accepts the keyword arguments pose, q_ref, qdot_ref or leader (by
        name, or **kwargs) also gets them: pose (n, 3) the measured [x, y, yaw] of every robot;
        with a formation, q_ref and qdot_ref (n, 2) each robot's own wheel-speed reference q_i*
        from the shared plan and its rate, and leader (5,) the virtual leader's [x, y, yaw, v,
        omega]; without a formation those three are None (ALGORITHM.md section 9).
    trace: False keeps only the summary (faster, less memory).
    Raises WorldError for bad input, SimulationError when the run fails, KeyboardInterrupt on
    Ctrl-C (nothing written).
    """
    summary, columns = _tocsim.run(world, law=law, engine=engine,
                                   out=None if out is None else str(out),
                                   controller=controller, trace=trace,
                                   controller_kwargs=[] if controller is None
                                   else _controller_keywords(controller))
    return Run(summary, columns)


def rollout(worlds, law=None, engine=None, settings=None, trace=True, threads=0):
    """Runs many worlds, or many variants of one, on all cores (threads=0) with the GIL released,
    each run on one core, and returns (summaries, traces): summaries a list of summary dicts and
    traces {column: array (runs, samples, n_robots)} when every run has the same shape (else a
    list of per-run dicts; {} with trace=False). The role of mujoco.rollout.

    worlds: a World or a list of them. settings: a list of override dicts (as load_world's set=),
        one run per dict, applied to the world (one World) or to each world in turn (as many
        worlds as dicts); e.g. [{"robots[0].v": v} for v in np.linspace(0, 0.2, 32)] for many
        initial states.
    law, engine: as for run(); built-in laws only (a Python law would need the GIL).
    The results equal run()'s, in order, whatever the thread count.
    """
    worlds = [worlds] if isinstance(worlds, World) else list(worlds)
    if settings is not None:
        settings = list(settings)
        if len(worlds) == 1:
            worlds = worlds * len(settings)
        if len(worlds) != len(settings):
            raise ValueError(f"rollout: {len(worlds)} worlds and {len(settings)} settings")
        worlds = [w if not s else parse_world(w.source_text, set=s,
                                               base=os.path.dirname(w.file) or ".",
                                               name=os.path.basename(w.file))
                  for w, s in zip(worlds, settings)]
    results = _tocsim.run_many(worlds, law=law, engine=engine, trace=trace, threads=threads)
    summaries = [r[0] for r in results]
    traces = [r[1] for r in results]
    if not trace:
        return summaries, {}
    shapes = {tuple((k, v.shape) for k, v in t.items()) for t in traces}
    if len(shapes) != 1:
        return summaries, traces
    return summaries, {k: np.stack([t[k] for t in traces]) for k in traces[0]}


class Simulation(_tocsim.Simulation):
    """A run stepped from Python: read wheel_speeds (and poses), call step(tau) ticks + 1 times.

    Simulation(world, engine=None, out=None): engine "ideal" or "bullet" instead of the world's;
    out a run folder written when the run ends (as `tocsim run --out`).

    State: get_state() is the run so far (the world and every step's torques),
    Simulation.from_state(state) a new Simulation at that state, copy() branches this run (MPC,
    sampling), and a Simulation pickles (multiprocessing, Ray). They replay the steps from the start: the
    loop is deterministic, so the copy is bit for bit the run it copies, at a cost linear in the
    ticks. A copy writes no run folder (out is not copied).
    """

    def __init__(self, world, engine=None, out=None):
        super().__init__(world, engine=engine, out=None if out is None else str(out))
        self._engine = engine
        self._steps = []

    def step(self, tau, alpha=None):
        """Holds tau (n, 2) [tauR, tauL] (N m) over this tick, alpha (n,) logged; returns how
        many torques were clamped to +-tau_max. Raises WorldError for a wrong shape or NaN
        (nothing happens then), SimulationError when the run failed or is over, or when another
        thread is stepping this Simulation."""
        tau = np.array(tau, dtype=np.float64)
        alpha = None if alpha is None else np.array(alpha, dtype=np.float64)
        clamped = super().step(tau, alpha)
        self._steps.append((tau, alpha))
        return clamped

    def get_state(self):
        """The run so far: {"world", "engine", "tick", "steps"} (steps: [(tau, alpha), ...])."""
        return {"world": self.world, "engine": self._engine, "tick": self.tick,
                "steps": list(self._steps)}

    @classmethod
    def from_state(cls, state):
        """A new Simulation at `state` (get_state()'s), replayed from the start."""
        sim = cls(state["world"], engine=state["engine"])
        for tau, alpha in state["steps"]:
            sim.step(tau, alpha)
        return sim

    def copy(self):
        """A new Simulation at this one's state (no run folder)."""
        return Simulation.from_state(self.get_state())

    def __reduce__(self):
        return (Simulation.from_state, (self.get_state(),))


def read_run(path):
    """Reads a run folder written by `tocsim run` (summary.json, trace.csv; Bullet runs add the
    slipR and slipL columns). Raises WorldError naming the file and line when it is broken."""
    summary, columns = _tocsim.read_run(str(path))
    return Run(summary, columns)


register_with_gymnasium()
