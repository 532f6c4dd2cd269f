# SPDX-License-Identifier: Apache-2.0
"""tocsim from Python: load worlds, run them, step them from a loop, read run folders.

    import tocsim
    w = tocsim.load_world("worlds/six_robots.yaml", set={"tau_max": 0.05})
    r = tocsim.run(w, law="timeopt")          # nothing written unless out="DIR"
    r.summary["convergence_time"], r.trace["wR"].shape   # (ticks + 1, n_robots)

Arrays are numpy float64 in SI units; wheel pairs are [right, left] as in trace.csv.
"""
import inspect

from ._tocsim import World, Simulation, SimulationError, WorldError, load_world, __version__
from . import _tocsim
from ._paths import data_dir, find_world
from .env import ConsensusEnv, register_with_gymnasium

__all__ = ["World", "Simulation", "Run", "WorldError", "SimulationError", "ConsensusEnv",
           "load_world", "run", "read_run", "data_dir", "find_world", "__version__"]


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
    Raises WorldError for bad input, SimulationError when the run fails.
    """
    summary, columns = _tocsim.run(world, law=law, engine=engine,
                                   out=None if out is None else str(out),
                                   controller=controller, trace=trace,
                                   controller_kwargs=[] if controller is None
                                   else _controller_keywords(controller))
    return Run(summary, columns)


def read_run(path):
    """Reads a run folder written by `tocsim run` (summary.json, trace.csv; Bullet runs add the
    slipR and slipL columns). Raises WorldError naming the file and line when it is broken."""
    summary, columns = _tocsim.read_run(str(path))
    return Run(summary, columns)


register_with_gymnasium()
