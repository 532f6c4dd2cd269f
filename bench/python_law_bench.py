#!/usr/bin/env python3
"""The cost of a law written in Python, per tick, against the built-in law in the same run.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_law_bench.py [--robots N] [--repeat R]

Runs one world (the six-robot paper world, or N robots on a grid) in memory with the built-in
consensus law, then with the same law as a numpy callable (tocsim.run(controller=...)), with a
callable that only returns zeros (the crossing alone), and through the step loop
(tocsim.Simulation). Prints the best of R repetitions per variant and the ratios to the built-in.
"""
import argparse
import pathlib
import time

import numpy as np

import tocsim

ROOT = pathlib.Path(__file__).resolve().parents[1]


def best_of(repeat, fn):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", type=int, default=6)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    settings = {"controller.gain": 1.0}
    if args.robots != 6:
        settings["robots"] = f"{{count: {args.robots}, columns: 10, spacing: 0.5, v: [0, 0.2], omega: [-1, 1]}}"
    w = tocsim.load_world(str(ROOT / "worlds" / "six_robots.yaml"), set=settings)
    n, ticks = w.n_robots, w.ticks
    p, H = w.params, w.graph["H"]
    C = np.array([[p["c1"], p["c2"]], [p["c2"], p["c1"]]])
    zeros = np.zeros((n, 2))

    def numpy_law(t, q, q_r):
        return -(C @ (H @ (q - q_r)).T).T

    def step_loop():
        sim = tocsim.Simulation(w)
        while not sim.done:
            sim.step(numpy_law(sim.t, sim.wheel_speeds, sim.reference))

    variants = {
        "built-in consensus": lambda: tocsim.run(w, law="consensus", trace=False),
        "Python callable, numpy law": lambda: tocsim.run(w, controller=numpy_law, trace=False),
        "Python callable, returns zeros": lambda: tocsim.run(w, controller=lambda t, q, q_r: zeros,
                                                            trace=False),
        "step loop, numpy law": step_loop,
    }
    base = None
    print(f"{n} robots, {ticks} ticks, best of {args.repeat}")
    for name, fn in variants.items():
        seconds = best_of(args.repeat, fn)
        per_tick = seconds / (ticks + 1) * 1e6
        base = base or per_tick
        print(f"{name:32s} {per_tick:9.2f} us/tick  {per_tick / base:7.1f}x")


if __name__ == "__main__":
    main()
