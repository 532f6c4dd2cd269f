#!/usr/bin/python3
"""Formats the benchmark JSON of scripts/bench.sh as renders/bench/results.md (issue 8)."""
import json
import os
import sys


def load(folder, name):
    path = os.path.join(folder, name + ".json")
    if not os.path.exists(path):
        return {}, {}
    with open(path) as f:
        data = json.load(f)
    rows = {}
    for b in data.get("benchmarks", []):
        key = b["name"].split("/iterations:")[0].split("/min_time:")[0]
        key = key.replace("/real_time", "")
        rows[key] = b
    return rows, data.get("context", {})


def get(rows, key, counter):
    b = rows.get(key)
    if b is None or counter not in b:
        return None
    return float(b[counter])


def fmt(v, unit=""):
    if v is None:
        return "n/a"
    if abs(v) >= 1e6:
        return f"{v / 1e6:.2f} M{unit}"
    if abs(v) >= 1e4:
        return f"{v / 1e3:.1f} k{unit}"
    if abs(v) >= 100:
        return f"{v:.0f}{unit}"
    return f"{v:.3g}{unit}"


def ratio(a, b):
    return "n/a" if a is None or b in (None, 0) else f"{a / b:.2f}x"


def main():
    folder = sys.argv[1]
    bullet, ctx = load(folder, "bullet")
    ideal, _ = load(folder, "ideal")
    render, _ = load(folder, "render")
    out = []
    out.append("# Speed (issue 8)\n")
    out.append("Written by `scripts/bench.sh`. Every ratio is against a baseline measured in the same "
               "run, on the same machine, at the same load.\n")
    load_avg = os.getloadavg()
    out.append(f"Machine: {ctx.get('num_cpus', '?')} CPUs at {ctx.get('mhz_per_cpu', '?')} MHz, "
               f"load average {load_avg[0]:.1f} when the table was written "
               f"(benchmarks started {ctx.get('date', '?')}; build {ctx.get('library_build_type', '?')} "
               "Google Benchmark).\n")
    out.append("| # | figure | value | baseline (same run) | baseline value | ratio |")
    out.append("|---|---|---|---|---|---|")

    def row(n, fig, val, base, base_val, r):
        out.append(f"| {n} | {fig} | {val} | {base} | {base_val} | {r} |")

    b100_2 = "BM_Bullet/100/200/2/1000/0"
    b100_1 = "BM_Bullet/100/200/1/1000/0"
    b100_cap = "BM_Bullet/100/200/1/0/0"
    raw100 = "BM_RawBullet/100/200/0"
    raw100e = "BM_RawBullet/100/200/1000"
    rt = lambda k: get(bullet, k, "realtime_x")
    rtps = lambda k: get(bullet, k, "robot_ticks_per_s")
    row(1, "Bullet, 100 robots, 2 threads, x real time", fmt(rt(b100_2)), "raw Bullet loop, 1 world, 1 thread, no early exit",
        fmt(rt(raw100)), ratio(rt(b100_2), rt(raw100)))
    row("1b", "same, robot-ticks/s", fmt(rtps(b100_2)), "tocsim, 1 thread, 50 sweeps always (the solver before issue 8)",
        fmt(rtps(b100_cap)), ratio(rtps(b100_2), rtps(b100_cap)))
    row("1c", "Bullet, 100 robots, 1 thread, early exit", fmt(rtps(b100_1)), "raw Bullet loop with the same early exit",
        fmt(rtps(raw100e)), ratio(rtps(b100_1), rtps(raw100e)))
    row("1d", "solver sweeps per step, early exit", fmt(get(bullet, b100_1, "sweeps_per_step")), "cap",
        fmt(get(bullet, b100_cap, "sweeps_per_step")), ratio(get(bullet, b100_1, "sweeps_per_step"), get(bullet, b100_cap, "sweeps_per_step")))
    b1k_2 = "BM_Bullet/1000/20/2/1000/0"
    b1k_1 = "BM_Bullet/1000/20/1/1000/0"
    raw1k = "BM_RawBullet/1000/2/1000"
    row(2, "Bullet, 1000 robots: building the world (s)", fmt(get(bullet, b1k_2, "build_s")), "raw Bullet, one world",
        fmt(get(bullet, raw1k, "build_s")), ratio(get(bullet, b1k_2, "build_s"), get(bullet, raw1k, "build_s")))
    row("2b", "Bullet, 1000 robots, 2 threads, x real time", fmt(rt(b1k_2)), "raw Bullet loop with the same early exit",
        fmt(rt(raw1k)), ratio(rt(b1k_2), rt(raw1k)))
    row(3, "threads: 100 robots on 2 threads", fmt(rtps(b100_2)), "1 thread", fmt(rtps(b100_1)), ratio(rtps(b100_2), rtps(b100_1)))
    row("3b", "threads: 1000 robots on 2 threads", fmt(rtps(b1k_2)), "1 thread", fmt(rtps(b1k_1)), ratio(rtps(b1k_2), rtps(b1k_1)))

    soa2 = get(ideal, "BM_EngineSoa/1000000/2", "robot_ticks_per_s")
    soa1 = get(ideal, "BM_EngineSoa/1000000/1", "robot_ticks_per_s")
    aos = get(ideal, "BM_EngineAosReference/1000000", "robot_ticks_per_s")
    bw2 = get(ideal, "BM_Triad/2", "bytes_per_s")
    bpr = get(ideal, "BM_EngineSoa/1000000/2", "bytes_per_robot_tick")
    bound = bw2 / bpr if bw2 and bpr else None
    row(4, "ideal engine, 1 M robots, 2 threads (robot-ticks/s)", fmt(soa2), "the engine before issue 8 (AoS, 1 thread)", fmt(aos), ratio(soa2, aos))
    row("4b", "same, 1 thread", fmt(soa1), "the engine before issue 8", fmt(aos), ratio(soa1, aos))
    row("4c", "same, 2 threads", fmt(soa2), f"bandwidth bound: triad {fmt(bw2, 'B/s')} / {fmt(bpr)} B per robot-tick", fmt(bound), ratio(soa2, bound))
    tl2 = get(ideal, "BM_TickLoop/1000000/2", "robot_ticks_per_s")
    tl1 = get(ideal, "BM_TickLoop/1000000/1", "robot_ticks_per_s")
    row("4d", "whole tick loop, 1 M robots, 2 threads", fmt(tl2), "1 thread", fmt(tl1), ratio(tl2, tl1))

    vid = get(render, "BM_SimulateAndRenderMp4SixRobots", "realtime_x")
    f6 = get(render, "BM_Frame1280x720/6/4", "real_time")
    f100 = get(render, "BM_Frame1280x720/100/4", "real_time")
    row(5, "video: six robots to 720p 30 fps MP4, x real time", fmt(vid), "real time", "1", fmt(vid) + "x" if vid else "n/a")
    row("5b", "1280x720 frame, 100 robots (ms)", fmt(f100), "6 robots (ms)", fmt(f6), ratio(f100, f6))

    with_trace = get(bullet, "BM_Bullet/100/200/2/1000/1", "robot_ticks_per_s")
    every10 = get(bullet, "BM_Bullet/100/200/2/1000/10", "robot_ticks_per_s")
    none = rtps(b100_2)
    share = lambda w: None if w is None or none is None else 1.0 - w / none
    row(6, "trace.csv every tick: share of a 100-robot tick", fmt(share(with_trace)), "no trace", fmt(none), ratio(with_trace, none))
    row("6b", "trace.csv with --log-every 10: share", fmt(share(every10)), "no trace", fmt(none), ratio(every10, none))

    out.append("\nWhat the solver's early exit costs (`bullet.solver_tolerance`, one robot, equal "
               "torques for 0.2 s; the tests allow 1 % and 1e-6 rad):\n")
    out.append("| tolerance (m/s) | forward acceleration vs closed form (ppm) | heading drift (rad) |")
    out.append("|---|---|---|")
    for arg, tol in [(0, "0 (cap only)"), (100, "1e-7"), (1000, "1e-6 (default)"), (3000, "3e-6"), (10000, "1e-5")]:
        key = f"BM_Accuracy/{arg}"
        out.append(f"| {tol} | {fmt(get(bullet, key, 'forward_accel_err_ppm'))} | "
                   f"{fmt(get(bullet, key, 'heading_drift_rad'))} |")
    print("\n".join(out))


if __name__ == "__main__":
    main()
