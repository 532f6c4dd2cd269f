#!/usr/bin/python3
"""Formats the benchmark JSON of scripts/bench.sh as renders/bench/results.md."""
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
        if b.get("run_type") == "aggregate":
            continue
        key = b["name"].split("/iterations:")[0].split("/min_time:")[0]
        key = key.replace("/real_time", "")
        # repetitions of one benchmark: the best of them (the least disturbed by other work)
        old = rows.get(key)
        if old is None or b.get("robot_ticks_per_s", 0) > old.get("robot_ticks_per_s", 0):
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
    trace, _ = load(folder, "trace")
    out = []
    out.append("# Speed\n")
    out.append("Written by `scripts/bench.sh`. Every ratio is against a baseline measured in the same "
               "run, on the same machine, at the same load.\n")
    load_avg = os.getloadavg()
    out.append(f"Machine: {ctx.get('num_cpus', '?')} CPUs at {ctx.get('mhz_per_cpu', '?')} MHz, "
               f"load average {load_avg[0]:.1f} when the table was written "
               f"(benchmarks started {ctx.get('date', '?')}; build {ctx.get('library_build_type', '?')} "
               "Google Benchmark).\n")
    for part in ("bullet", "ideal", "render", "trace"):
        path = os.path.join(folder, part + ".load")
        if os.path.exists(path):
            with open(path) as f:
                out.append(f"- `{part}` ran at {f.read().strip()}")
    out.append("")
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
    row("1b", "same, robot-ticks/s", fmt(rtps(b100_2)), "tocsim, 1 thread, 50 sweeps always (the solver in its first version)",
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
    for n_robots, ticks, num in ((100, 200, "3c"), (1000, 20, "3d")):
        p1 = rtps(f"BM_BulletPioneer/{n_robots}/{ticks}/1/1000/0")
        p2 = rtps(f"BM_BulletPioneer/{n_robots}/{ticks}/2/1000/0")
        row(num, f"threads: {n_robots} pioneers on 2 threads, best of 5 (x real time {fmt(rt(f'BM_BulletPioneer/{n_robots}/{ticks}/2/1000/0'))})",
            fmt(p2), "1 thread, best of 5", fmt(p1), ratio(p2, p1))
    us = lambda n_robots: get(bullet, f"BM_BulletPioneer/{n_robots}/5/2/1000/0", "us_per_robot_tick")
    share = lambda n_robots: get(bullet, f"BM_BulletPioneer/{n_robots}/5/2/1000/0", "refined_share")
    for n_robots, num in ((3000, "7"), (5000, "7b")):
        row(num, f"Bullet, {n_robots} pioneers, 2 threads: us per robot-tick (share of ticks re-run {fmt(share(n_robots))})",
            fmt(us(n_robots)), f"1000 pioneers (share re-run {fmt(share(1000))})", fmt(us(1000)), ratio(us(n_robots), us(1000)))

    soa2 = get(ideal, "BM_EngineSoa/1000000/2", "robot_ticks_per_s")
    soa1 = get(ideal, "BM_EngineSoa/1000000/1", "robot_ticks_per_s")
    aos = get(ideal, "BM_EngineAosReference/1000000", "robot_ticks_per_s")
    bw2 = get(ideal, "BM_Triad/2", "bytes_per_s")
    bpr = get(ideal, "BM_EngineSoa/1000000/2", "bytes_per_robot_tick")
    bound = bw2 / bpr if bw2 and bpr else None
    row(4, "ideal engine, 1 M robots, 2 threads (robot-ticks/s)", fmt(soa2), "the engine in its first version (AoS, 1 thread)", fmt(aos), ratio(soa2, aos))
    row("4b", "same, 1 thread", fmt(soa1), "the engine in its first version", fmt(aos), ratio(soa1, aos))
    row("4c", "same, 2 threads", fmt(soa2), f"bandwidth bound: triad {fmt(bw2, 'B/s')} / {fmt(bpr)} B per robot-tick", fmt(bound), ratio(soa2, bound))
    tl2 = get(ideal, "BM_TickLoop/1000000/2", "robot_ticks_per_s")
    tl1 = get(ideal, "BM_TickLoop/1000000/1", "robot_ticks_per_s")
    row("4d", "whole tick loop, 1 M robots, 2 threads", fmt(tl2), "1 thread", fmt(tl1), ratio(tl2, tl1))
    row("4e", "whole tick loop against its engine, 1 M robots, 2 threads", fmt(tl2), "the engine alone (sample + step), 2 threads", fmt(soa2), ratio(tl2, soa2))
    row("4f", "same, 1 thread", fmt(tl1), "the engine alone, 1 thread", fmt(soa1), ratio(tl1, soa1))

    vid = get(render, "BM_SimulateAndRenderMp4SixRobots", "realtime_x")
    cmd4 = get(render, "BM_RenderCommandSixRobots/4", "realtime_x")
    cmd0 = get(render, "BM_RenderCommandSixRobots/0", "realtime_x")
    cpu4 = get(render, "BM_RenderCommandSixRobots/4", "cpu_s_per_video_s")
    cpu0 = get(render, "BM_RenderCommandSixRobots/0", "cpu_s_per_video_s")
    cores = ctx.get("num_cpus")
    row(5, "video: `tocsim render` six robots to 720p 30 fps MP4, --msaa 4, x real time", fmt(cmd4), "real time", "1", fmt(cmd4) + "x" if cmd4 else "n/a")
    row("5a", "same, --msaa 0", fmt(cmd0), "real time", "1", fmt(cmd0) + "x" if cmd0 else "n/a")
    row("5b", "same, CPU-s per video-s (tocsim + ffmpeg), --msaa 4", fmt(cpu4), f"cores of the machine", f"{cores}", ratio(cpu4, cores))
    row("5c", "same, CPU-s per video-s, --msaa 0", fmt(cpu0), f"cores of the machine", f"{cores}", ratio(cpu0, cores))
    row("5d", "video while simulating (`run --video`, Bullet), x real time", fmt(vid), "real time", "1", fmt(vid) + "x" if vid else "n/a")
    for msaa in (4, 0):
        f6 = get(render, f"BM_Frame1280x720/6/{msaa}/1", "real_time")
        c6 = get(render, f"BM_Frame1280x720/6/{msaa}/1", "cpu_ms")
        c0 = get(render, f"BM_Frame1280x720/6/{msaa}/0", "cpu_ms")
        f100 = get(render, f"BM_Frame1280x720/100/{msaa}/1", "real_time")
        c100 = get(render, f"BM_Frame1280x720/100/{msaa}/1", "cpu_ms")
        row("5e" if msaa else "5g", f"1280x720 frame, 6 robots, {msaa}x MSAA: wall ms / CPU ms", f"{fmt(f6)} / {fmt(c6)}", "clear-only frame (CPU ms)", fmt(c0), ratio(c6, c0))
        row("5f" if msaa else "5h", f"1280x720 frame, 100 robots, {msaa}x MSAA: wall ms / CPU ms", f"{fmt(f100)} / {fmt(c100)}", "6 robots (CPU ms)", fmt(c6), ratio(c100, c6))

    with_trace = get(bullet, "BM_Bullet/100/200/2/1000/1", "robot_ticks_per_s")
    every10 = get(bullet, "BM_Bullet/100/200/2/1000/10", "robot_ticks_per_s")
    none = rtps(b100_2)
    share = lambda w: None if w is None or none is None else 1.0 - w / none
    row(6, "trace.csv every tick: share of a 100-robot tick", fmt(share(with_trace)), "no trace", fmt(none), ratio(with_trace, none))
    row("6b", "trace.csv with --log-every 10: share", fmt(share(every10)), "no trace", fmt(none), ratio(every10, none))
    # the writer alone, replaying recorded ticks, against the Bullet tick of the same run
    tick1 = get(trace, "BM_Bullet/100/200/1/1000/0", "robot_ticks_per_s")
    tick2 = get(trace, "BM_Bullet/100/200/2/1000/0", "robot_ticks_per_s")
    for n, le in (("6c", 1), ("6d", 10)):
        now = get(trace, f"BM_TraceWriter/100/{le}", "us_per_tick")
        before = get(trace, f"BM_TraceWriterBefore/100/{le}", "us_per_tick")
        for threads, tick in ((1, tick1), (2, tick2)):
            tick_us = 100 / tick * 1e6 if tick else None
            row(n, f"trace writer, log every {le}, us per tick / share of a 100-robot tick on {threads} thread(s)",
                f"{fmt(now)} / {fmt(now / tick_us if now and tick_us else None)}", "Bullet tick (us)", fmt(tick_us), ratio(now, tick_us))
        row(n, f"trace writer, log every {le}, us per tick", fmt(now), "the writer in its first version (same bytes)", fmt(before), ratio(now, before))

    out.append("\nWhat the solver's early exit costs (`bullet.solver_tolerance`, one robot, equal "
               "torques for 0.2 s; the tests allow 1 % and 1e-6 rad):\n")
    out.append("| tolerance (m/s) | forward acceleration vs closed form (ppm) | heading drift (rad) |")
    out.append("|---|---|---|")
    for arg, tol in [(0, "0 (cap only)"), (100, "1e-7"), (1000, "1e-6 (default)"), (3000, "3e-6"), (10000, "1e-5")]:
        key = f"BM_Accuracy/{arg}"
        out.append(f"| {tol} | {fmt(get(bullet, key, 'forward_accel_err_ppm'))} | "
                   f"{fmt(get(bullet, key, 'heading_drift_rad'))} |")
    plugin, _ = load(folder, "plugin")
    out.append("\nWhat a controller plugin costs per tick (ideal engine, timeopt-local on a "
               "ring, 1 thread):\n")
    out.append("| robots | built in (us/tick) | plugin in the process (us/tick) | "
               "isolated plugin (us/tick) | isolation's cost per tick (us) |")
    out.append("|---|---|---|---|---|")
    for n in (6, 100):
        us = [get(plugin, f"BM_PluginTick/{n}/{m}", "us_per_tick") for m in (0, 1, 2)]
        extra = None if None in (us[1], us[2]) else us[2] - us[1]
        out.append(f"| {n} | {fmt(us[0])} | {fmt(us[1])} | {fmt(us[2])} | {fmt(extra)} |")
    start = os.path.join(folder, "start.md")
    if os.path.exists(start):
        out.append("\nProcess start and sweep throughput (bench/sweep_start.sh: the first binary is "
                   "the build before the change, alternated round by round with this build):\n")
        with open(start) as f:
            out.append(f.read().rstrip("\n"))
    print("\n".join(out))


if __name__ == "__main__":
    main()
