"""tocsim from Python: load worlds, run them, step them from a loop, read run folders.

    import tocsim
    w = tocsim.load_world("worlds/six_robots.yaml", set={"tau_max": 0.05})
    r = tocsim.run(w, law="timeopt")          # nothing written unless out="DIR"
    r.summary["convergence_time"], r.trace["wR"].shape   # (ticks + 1, n_robots)

Arrays are numpy float64 in SI units; wheel pairs are [right, left] as in trace.csv.
"""
from ._tocsim import World, Simulation, SimulationError, WorldError, load_world, __version__
from . import _tocsim
from .env import ConsensusEnv, register_with_gymnasium

__all__ = ["World", "Simulation", "Run", "WorldError", "SimulationError", "ConsensusEnv",
           "load_world", "run", "read_run", "__version__"]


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


def run(world, law=None, engine=None, out=None, controller=None, trace=True):
    """Runs `world` to its duration and returns a Run.

    law: a built-in law ("consensus", "timeopt", "timeopt-local") instead of the world's.
    engine: "ideal" or "bullet" instead of the world's.
    out: a run folder to write (as `tocsim run --out`); None: nothing is written.
    controller: a Python law called every tick as controller(t, q, q_r) with q (n, 2) the
        measured wheel speeds and q_r (2,) the reference; it returns torques (n, 2) [tauR, tauL]
        (N m), or (torques, alpha) with alpha (n,) for the trace. The loop clamps to +-tau_max.
        A wrong shape or a NaN raises SimulationError naming the tick (and robot); an exception
        of its own propagates. Nothing is written when the run fails.
    Raises WorldError for bad input, SimulationError when the run fails.
    """
    summary, columns = _tocsim.run(world, law=law, engine=engine,
                                   out=None if out is None else str(out),
                                   controller=controller, trace=trace)
    return Run(summary, columns)


def read_run(path):
    """Reads a run folder written by `tocsim run` (summary.json, trace.csv; Bullet runs add the
    slipR and slipL columns). Raises WorldError naming the file and line when it is broken."""
    summary, columns = _tocsim.read_run(str(path))
    return Run(summary, columns)


register_with_gymnasium()
