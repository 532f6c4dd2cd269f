#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Sweeps the torque limit of a world with the tocsim module and draws the convergence time t_c
and the lower bound T* against it (gnuplot, PNG). Prints the table as CSV.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/sweep_tau_max.py \
        --world worlds/six_robots.yaml --tau-max 0.01 0.02 0.05 0.1 --out tc_vs_tau.png
"""
import argparse
import shutil
import subprocess
import sys

import tocsim


def sweep(world, taus, law, duration):
    """One in-memory run per tau_max: rows of (tau_max, t_c or None, T*)."""
    rows = []
    for tau in taus:
        settings = {"tau_max": tau}
        if duration is not None:
            settings["duration"] = duration
        summary = tocsim.run(tocsim.load_world(world, set=settings), law=law, trace=False).summary
        rows.append((tau, summary["convergence_time"], summary["lower_bound"]))
    return rows


def draw(rows, law, out):
    """t_c and T* against tau_max on log-log axes, with gnuplot."""
    data = "\n".join(f"{tau} {'NaN' if tc is None else tc} {lb}" for tau, tc, lb in rows)
    script = f"""
set terminal pngcairo size 800,500
set output '{out}'
set logscale xy
set xlabel 'tau_max (N m)'
set ylabel 'time (s)'
set key top right
set grid
plot '-' using 1:2 with linespoints title 't_c ({law})', '-' using 1:3 with lines dashtype 2 title 'T* (lower bound)'
{data}
e
{data}
e
"""
    subprocess.run(["gnuplot"], input=script, text=True, check=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--world", default="worlds/six_robots.yaml")
    parser.add_argument("--tau-max", type=float, nargs="+", default=[0.01, 0.02, 0.05, 0.1, 0.2])
    parser.add_argument("--law", default="timeopt")
    parser.add_argument("--duration", type=float, help="s, instead of the world's")
    parser.add_argument("--out", default="tc_vs_tau_max.png", help="the PNG to write")
    args = parser.parse_args()
    try:
        rows = sweep(args.world, args.tau_max, args.law, args.duration)
    except tocsim.WorldError as e:
        print(e, file=sys.stderr)
        return 2
    print("tau_max,convergence_time,lower_bound")
    for tau, tc, lb in rows:
        print(f"{tau},{'' if tc is None else tc},{lb}")
    if shutil.which("gnuplot") is None:
        print("gnuplot is not installed: no plot", file=sys.stderr)
        return 1
    draw(rows, args.law, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
