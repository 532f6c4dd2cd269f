#!/usr/bin/python3
"""A hostile-input campaign against the `tocsim` binary: bad worlds, URDFs, flags,
plugins, run folders and signals, each run in a fresh folder, each checked against the README's
rule for what a run leaves behind:

- refused input: exit 2, a message naming the file, line or key, nothing written;
- a run stopped at run time: exit 1, a complete folder (summary.json with an anomaly block,
  trace.csv ending in a whole row), no staging or temporary file left;
- a run that succeeds: exit 0, a complete folder;
- never a signal death, an exit code other than 0/1/2, an "internal error", or a hang.

  campaign.py TOCSIM SOURCE_DIR PLUGIN_DIR   (PLUGIN_DIR holds libbroken_plugin_*.so)

Prints one line per case and the counts (cases, crashes, hangs, partial outputs, wrong exit
codes, unhelpful messages, wrong results: a case's own check of what it wrote); exits 1 if any
count but the first is not 0.
"""
import csv
import fcntl
import json
import os
import resource
import signal
import stat
import subprocess
import sys
import tempfile
import time

TOCSIM, SOURCE, PLUGINS = sys.argv[1], sys.argv[2], sys.argv[3]
BURGER = os.path.join(SOURCE, "models", "burger", "burger.urdf")
TIMEOUT_S = 60

with open(BURGER, encoding="utf-8") as f:
    URDF = f.read()


def world(robot="robot.urdf", name="w", extra="", controller="{law: timeopt}", engine="ideal",
          duration="0.02", dt="0.001", robots="robots: {count: 3, v: [0, 0.2]}\n"):
    return (f"name: {name}\nrobot: {robot}\nengine: {engine}\ntau_max: 0.02\nduration: {duration}\n"
            f"dt: {dt}\nreference: {{v: 0.2, omega: 0.5}}\ncontroller: {controller}\n"
            f"graph: {{topology: ring, pinned: [0]}}\n{robots}{extra}")


def plugin(mode):
    return os.path.join(PLUGINS, f"libbroken_plugin_{mode}.so")


def urdf(old, new, count=1):
    assert old in URDF, old
    return URDF.replace(old, new, count)


CASES = []


def case(name, expect, files, args=None, says=None, setup=None, signal_after=None,
         unchanged=False, cleanup=None, check=None, env=None, file_limit=None, signal_when=None,
         stopped_run=True):
    """files: {name: text or bytes}; args: the command line after `tocsim` (default: run w.yaml);
    says: a substring the error output must hold (the file, key or flag it is about);
    check(d, output): '' when the result is right, else what is wrong with it; env: variables
    added to the environment; file_limit: `ulimit -f` in bytes; signal_when(d): when to send
    signal_after (default: once a staging folder appears in d); stopped_run=False: an exit 1 of
    `run` that is not the run's own stop (its video failed), so its folder is a whole good run."""
    CASES.append(dict(name=name, expect=expect, files=files, args=args, says=says, setup=setup,
                      signal_after=signal_after, unchanged=unchanged, cleanup=cleanup,
                      check=check, env=env, file_limit=file_limit, signal_when=signal_when,
                      stopped_run=stopped_run))


def bad_world(name, text, says, robot_text=URDF):
    case(name, 2, {"w.yaml": text, "robot.urdf": robot_text}, says=says)


def bad_urdf(name, robot_text, says, engine="ideal"):
    case(name, 2, {"w.yaml": world(engine=engine), "robot.urdf": robot_text}, says=says)


def bad_flag(name, flags, says):
    case(name, 2, {"w.yaml": world(), "robot.urdf": URDF}, args=["run", "w.yaml", *flags],
         says=says)


# --- world files -------------------------------------------------------------------------
W = world()
bad_world("world: latin-1 name", W.replace("name: w", "name: caf\xe9").encode("latin-1"), "w.yaml")
bad_world("world: newline in name", W.replace("name: w", 'name: "a\\nb"'), "name")
bad_world("world: tab control char in name", W.replace("name: w", 'name: "a\\tb"'), "name")
bad_world("world: nested 10000 deep", W + "x: " + "[" * 10000 + "]" * 10000 + "\n", "w.yaml")
bad_world("world: second document", W + "---\nname: other\n", "w.yaml")
bad_world("world: unknown key", W + "tau_maxx: 1\n", "tau_maxx")
bad_world("world: duplicate key", W + "tau_max: 0.03\n", "tau_max")
bad_world("world: empty", "", "w.yaml")
bad_world("world: a scalar", "42\n", "w.yaml")
bad_world("world: binary garbage", bytes(range(256)) * 4, "w.yaml")
bad_world("world: syntax error", W + "robots: [\n", "w.yaml")
for key, value in [("tau_max", "abc"), ("tau_max", "-1"), ("tau_max", "0"), ("tau_max", ".nan"),
                   ("tau_max", ".inf"), ("tau_max", "1e400"), ("duration", "-1"),
                   ("duration", "0.2005"), ("dt", "0"), ("dt", "-0.001"), ("dt", "1.0")]:
    bad_world(f"world: {key} = {value}", W.replace(f"{key}: " + {"tau_max": "0.02",
              "duration": "0.02", "dt": "0.001"}[key], f"{key}: {value}"), key)
bad_world("world: 1e9 ticks", world(duration="1e6"), "dt")
for count in ["0", "-1", "2.5", "1e9", "abc"]:
    bad_world(f"world: robots.count = {count}", world(robots=f"robots: {{count: {count}}}\n"),
              "count")
bad_world("world: spacing 1e308", world(robots="robots: {count: 3, spacing: 1e308}\n"), "spacing")
bad_world("world: empty robot list", world(robots="robots: []\n"), "robots")
bad_world("world: pinned out of range", W.replace("pinned: [0]", "pinned: [7]"), "pinned")
bad_world("world: unknown topology", W.replace("topology: ring", "topology: torus"), "topology")
bad_world("world: unknown law", world(controller="{law: fastest}"), "law")
bad_world("world: gain inf", world(controller="{law: consensus, gain: .inf}"), "gain")
bad_world("world: gain 0", world(controller="{law: consensus, gain: 0}"), "gain")
bad_world("world: alpha_max -1", world(controller="{law: timeopt, alpha_max: -1}"), "alpha_max")
bad_world("world: reference v nan", W.replace("{v: 0.2, omega: 0.5}", "{v: .nan, omega: 0.5}"),
          "reference")
bad_world("world: missing plugin", world(controller="{plugin: /nonexistent/libx.so}"), "plugin")
bad_world("world: isolate without plugin", world(controller="{law: timeopt, isolate: true}"),
          "isolate")
bad_world("world: deadline without isolate",
          world(controller="{plugin: " + plugin("inf_torque") + ", deadline: 1}"), "deadline")
bad_world("world: missing robot key", W.replace("robot: robot.urdf\n", ""), "robot")
bad_world("world: robot URDF missing", world(robot="nothere.urdf"), "nothere.urdf")
bad_world("world: robot is a folder", world(robot="."), "robot")
bad_world("world: alias bomb", W + "x0: &a [1,1,1,1,1,1,1,1,1,1]\n" + "".join(
    f"x{k}: &a{k} [" + ", ".join(["*a" if k == 1 else f"*a{k - 1}"] * 10) + "]\n"
    for k in range(1, 9)), "w.yaml")
case("world: is a folder", 2, {"robot.urdf": URDF}, args=["run", "."], says="")
case("world: does not exist", 2, {}, args=["run", "nothere.yaml"], says="nothere.yaml")
case("world: /dev/zero", 2, {}, args=["run", "/dev/zero"], says="/dev/zero")
case("world: a FIFO", 2, {}, args=["run", "fifo.yaml"], says="fifo.yaml",
     setup=lambda d: os.mkfifo(os.path.join(d, "fifo.yaml")))
case("world: over 64 MB (sparse)", 2, {}, args=["run", "big.yaml"], says="64",
     setup=lambda d: os.truncate(open(os.path.join(d, "big.yaml"), "w").name, 65 << 20))

# --- URDF files --------------------------------------------------------------------------
bad_urdf("urdf: latin-1 joint name", urdf('"wheel_left_joint"', '"wheel_l\xe9ft_joint"')
         .encode("latin-1"), "robot.urdf")
bad_urdf("urdf: ixx nan", urdf('ixx="0.0031075"', 'ixx="nan"'), "robot.urdf")
bad_urdf("urdf: box size -1 0 nan", urdf('<box size="0.138 0.14 0.16"/></geometry>\n    </collision>',
         '<box size="-1 0 nan"/></geometry>\n    </collision>'), "robot.urdf", engine="bullet")
bad_urdf("urdf: link with two parents", urdf("</robot>", """  <joint name="extra" type="fixed">
    <parent link="wheel_left_link"/><child link="caster_link"/></joint>
</robot>"""), "caster_link")
bad_urdf("urdf: friction nan", urdf('<lateral_friction value="1.0"/>', '<lateral_friction value="nan"/>'),
         "friction")
bad_urdf("urdf: friction -5", urdf('<lateral_friction value="1.0"/>', '<lateral_friction value="-5"/>'),
         "friction")
bad_urdf("urdf: triangle inequality", urdf(
    'ixx="0.0031075" ixy="0" ixz="0" iyy="0.00306927" iyz="0" izz="0.00265678"',
    'ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="100"'), "base_link")
bad_urdf("urdf: zero inertia", urdf(
    'ixx="0.0031075" ixy="0" ixz="0" iyy="0.00306927" iyz="0" izz="0.00265678"',
    'ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"'), "base_link")
bad_urdf("urdf: wheel length 0 on bullet", urdf('<cylinder radius="0.033" length="0.018"/></geometry>\n    </collision>',
         '<cylinder radius="0.033" length="0"/></geometry>\n    </collision>'), "wheel_left_link",
         engine="bullet")
for mass in ["nan", "inf", "1e400", "-1", "0"]:
    bad_urdf(f"urdf: mass {mass}", urdf('<mass value="0.825"/>', f'<mass value="{mass}"/>'),
             "mass")
bad_urdf("urdf: DOCTYPE", urdf('<?xml version="1.0"?>', '<?xml version="1.0"?>\n<!DOCTYPE robot [<!ENTITY x "y">]>'),
         "DOCTYPE")
bad_urdf("urdf: 20000-deep XML", urdf("</robot>", "<a>" * 20000 + "</a>" * 20000 + "</robot>"),
         "robot.urdf")
bad_urdf("urdf: no robot element", '<?xml version="1.0"?>\n<notrobot/>\n', "robot")
bad_urdf("urdf: truncated", URDF[: len(URDF) // 2], "robot.urdf")
bad_urdf("urdf: empty", "", "robot.urdf")
bad_urdf("urdf: mesh geometry", urdf('<box size="0.138 0.14 0.16"/>', '<mesh filename="x.stl"/>'),
         "mesh")
bad_urdf("urdf: prismatic wheel", urdf('name="wheel_left_joint" type="continuous"',
         'name="wheel_left_joint" type="prismatic"'), "wheel")
bad_urdf("urdf: missing wheel joint", urdf('name="wheel_left_joint"', 'name="caster2_joint"'),
         "wheel")
bad_urdf("urdf: wheel radius nan", urdf('<cylinder radius="0.033" length="0.018"/></geometry>\n      <material',
         '<cylinder radius="nan" length="0.018"/></geometry>\n      <material'), "robot.urdf")

# --- flags -------------------------------------------------------------------------------
for flags, says in [(["--duration", "-1"], "--duration"), (["--duration", "abc"], "--duration"),
                    (["--dt", "abc"], "--dt"), (["--dt", "0.003"], "dt"),
                    (["--seed", "1e23"], "--seed"), (["--seed", "-1"], "--seed"),
                    (["--seed", "18446744073709551616"], "--seed"),
                    (["--gain", "inf"], "--gain"), (["--gain", "-1"], "--gain"),
                    (["--law", "foo"], "--law"), (["--engine", "foo"], "--engine"),
                    (["--alpha-max", "nan"], "--alpha-max"), (["--out", ""], "--out"),
                    (["--threads", "-1"], "--threads"), (["--log-every", "0"], "--log-every"),
                    (["--set", "tau_maxx=1"], "tau_maxx"), (["--set", "tau_max=abc"], "tau_max"),
                    (["--set", "noequals"], "--set"), (["--set", "robots[9].x=1"], "robots"),
                    (["--width", "0", "--video", "v.mp4"], "--width"),
                    (["--camera", "sideways", "--video", "v.mp4"], "--camera"),
                    (["--nosuchflag"], "--nosuchflag")]:
    bad_flag("flag: " + " ".join(flags), flags, says)
case("out: a dangling symlink", 2, {"w.yaml": W, "robot.urdf": URDF},
     args=["run", "w.yaml", "--out", "link"], says="link",
     setup=lambda d: os.symlink(os.path.join(d, "gone"), os.path.join(d, "link")))
case("out: a file", 2, {"w.yaml": W, "robot.urdf": URDF, "afile": "x"},
     args=["run", "w.yaml", "--out", "afile"], says="afile")
case("out: under a file", 2, {"w.yaml": W, "robot.urdf": URDF, "afile": "x"},
     args=["run", "w.yaml", "--out", "afile/run"], says="afile")


def read_only(d):
    os.mkdir(os.path.join(d, "ro"))
    os.chmod(os.path.join(d, "ro"), 0o555)


if os.geteuid() != 0:  # root writes into a read-only folder anyway
    case("out: read-only folder", 2, {"w.yaml": W, "robot.urdf": URDF},
         args=["run", "w.yaml", "--out", "ro/run"], says="ro", setup=read_only)

# --- plugins -----------------------------------------------------------------------------
for mode, says in [("wrong_abi", "ABI"), ("missing_symbol", "tocsim_plugin"),
                   ("create_fails", "create")]:
    bad_world(f"plugin: {mode}", world(controller="{plugin: " + plugin(mode) + "}"), "plugin")
for mode, isolate, says in [("inf_torque", False, "inf"), ("nan_alpha", False, "alpha"),
                            ("compute_fails", False, "status 7"), ("inf_torque", True, "inf"),
                            ("crashes", True, "signal 11"), ("aborts", True, "signal 6"),
                            ("hangs", True, "deadline")]:
    c = "{plugin: " + plugin(mode) + (", isolate: true" if isolate else "") + \
        (", deadline: 0.2" if mode == "hangs" else "") + "}"
    case(f"plugin: {mode}{' isolated' if isolate else ''}", 1,
         {"w.yaml": world(controller=c), "robot.urdf": URDF}, says=says)

# --- physics stops (exit 1, a complete folder with the anomaly) ----------------------------
case("physics: wheelie on bullet", 1,
     {"w.yaml": world(robot=os.path.join(SOURCE, "models/pioneer/pioneer.urdf"), engine="bullet",
                      duration="1.5", robots="robots:\n  - {x: 0, y: 0, v: 0}\n")
      .replace("tau_max: 0.02", "tau_max: 7.0").replace("{v: 0.2, omega: 0.5}", "{v: 400, omega: 0}")},
     says="wheelie")

# --- other commands on corrupt run folders ---------------------------------------------------
def corrupt_run(trace):
    """a real run folder (a good run into run/), then its trace.csv replaced by `trace`"""
    def setup(d):
        subprocess.run([TOCSIM, "run", "w.yaml", "--out", "run", "-q"], cwd=d, check=True,
                       stdout=subprocess.DEVNULL)
        with open(os.path.join(d, "run", "trace.csv"), "wb") as f:
            f.write(trace if isinstance(trace, bytes) else trace.encode("utf-8"))
    return setup


HEADER = "t,robot,x,y,yaw,v,omega,wR,wL,tauR,tauL,alpha,aR,aL,z,roll,pitch\n"
for cmd in ["plot", "render"]:
    for what, trace in [("empty trace", ""), ("header only", HEADER),
                        ("truncated row", HEADER + "0,0,1,2\n"),
                        ("nan in trace", HEADER + "0,0," + ",".join(["nan"] * 15) + "\n"),
                        ("a wrong header", HEADER.replace("yaw", "yew") + "0" + ",0" * 16 + "\n"),
                        ("binary trace", bytes(range(256)))]:
        case(f"{cmd}: {what}", 2, {"w.yaml": W, "robot.urdf": URDF}, args=[cmd, "run"],
             says="trace.csv", setup=corrupt_run(trace))
    case(f"{cmd}: no such folder", 2, {}, args=[cmd, "nothere"], says="nothere")
    case(f"{cmd}: summary.json not JSON", 2, {"w.yaml": W, "robot.urdf": URDF},
         args=[cmd, "run"], says="summary.json",
         setup=lambda d: (corrupt_run(HEADER)(d),
                          open(os.path.join(d, "run", "summary.json"), "w").write("{")))
case("compare: bad world", 2, {"w.yaml": W.replace("tau_max: 0.02", "tau_max: -1"),
                               "robot.urdf": URDF}, args=["compare", "w.yaml"], says="tau_max")
case("sweep: bad sweep file", 2, {"w.yaml": W, "robot.urdf": URDF,
                                  "s.yaml": "world: w.yaml\naxes:\n  tau_maxx: [1, 2]\n"},
     args=["sweep", "s.yaml", "--out", "sw"], says="s.yaml")
case("sweep: empty axis", 2, {"w.yaml": W, "robot.urdf": URDF,
                              "s.yaml": "world: w.yaml\naxes:\n  tau_max: []\n"},
     args=["sweep", "s.yaml", "--out", "sw"], says="s.yaml")

# --- signals ---------------------------------------------------------------------------------
# sent the moment the staging folder appears, ten times each: the signal then lands while the
# folder is being set up (a lock file and a staging folder, not yet counted as in progress, were
# once left behind that way)
for k in range(10):
    for sig in (signal.SIGTERM, signal.SIGINT):
        case(f"signal: {sig.name} as a long run starts writing ({k + 1})", 1,
             {"w.yaml": world(duration="100000"), "robot.urdf": URDF}, signal_after=sig)

# --- a full disk: a 1 MB tmpfs (root only); the run fails and leaves the folder as it was -----
def small_disk(d):
    os.mkdir(os.path.join(d, "full"))
    subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", os.path.join(d, "full")],
                   check=True)


def can_mount():
    with tempfile.TemporaryDirectory() as d:
        ok = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", d],
                            stderr=subprocess.DEVNULL).returncode == 0
        if ok:
            subprocess.run(["umount", d])
        return ok


if os.geteuid() == 0 and can_mount():
    case("disk: full while writing the trace", 1,
         {"w.yaml": world(duration="1.0", robots="robots: {count: 50}\n"), "robot.urdf": URDF},
         args=["run", "w.yaml", "--out", "full/run"], says="full/run", setup=small_disk,
         unchanged=True, cleanup=lambda d: subprocess.run(["umount", os.path.join(d, "full")]))

# --- studies, videos, plugins and URDF geometry (hardening, round three) ----------------------
def sweep_file(axes, extra="", name="s"):
    return f"name: {name}\nworld: w.yaml\naxes:\n{axes}{extra}"


def sweep_case(name, expect, sweep_text, world_text=W, says=None, out="sw", **kw):
    case(name, expect, {"w.yaml": world_text, "robot.urdf": URDF, "s.yaml": sweep_text},
         args=["sweep", "s.yaml", "-q", "--no-plots"] + (["--out", out] if out else []),
         says=says, **kw)


def sweep_rows(d, out="sw"):
    with open(os.path.join(d, out, "sweep.csv"), encoding="utf-8") as f:
        return list(csv.DictReader(f))


def rows_are(*statuses, says=()):
    """the sweep's rows have these statuses in run order; each failed one's message holds one of
    `says`"""
    def check(d, text):
        try:
            rows = sweep_rows(d)
        except OSError as e:
            return f"no sweep.csv: {e}"
        if [r["status"] for r in rows] != list(statuses):
            return f"sweep.csv rows {[(r['run'], r['status']) for r in rows]}, expected {statuses}"
        for r in rows:
            if r["status"] == "failed" and says and not any(x in r["message"] for x in says):
                return f"run {r['run']}'s message '{r['message'][:120]}' says none of {says}"
        return ""
    return check


def run_sweep_first(sweep_text, edit=None):
    """setup: the sweep run once into sw/, then `edit(d)`"""
    def setup(d):
        with open(os.path.join(d, "s.yaml"), "w", encoding="utf-8") as f:
            f.write(sweep_text)
        subprocess.run([TOCSIM, "sweep", "s.yaml", "--out", "sw", "-q", "--no-plots"], cwd=d,
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        if edit:
            edit(d)
    return setup


TWO = sweep_file("  tau_max: [0.02, 0.05]\n")

# a sweep that lost runs is never a success: each run without a folder is a failed row saying why
sweep_case("sweep: every run's plugin calls exit(1)", 1, TWO,
           world(controller="{plugin: " + plugin("exits") + "}"), says="2 of 2 runs failed",
           check=rows_are("failed", "failed", says=("exited with code 1",)))
sweep_case("sweep: every run's in-process plugin crashes", 1, TWO,
           world(controller="{plugin: " + plugin("crashes") + "}"), says="2 of 2 runs failed",
           check=rows_are("failed", "failed", says=("crashed in tocsim_plugin_compute",)))
sweep_case("sweep: runs past ulimit -f", 1, TWO, world(duration="1.0"), says="runs failed",
           file_limit=40000, check=rows_are("failed", "failed", says=("File too large", "EFBIG",
                                                                         "cannot write")))

# axes that set one world value twice would label rows with values the runs did not use
for what, axes, says in [
        ("a variant and a key both set tau_max",
         "  tau_max: [0.02, 0.05]\n  v:\n    a: {tau_max: 0.1}\n", "tau_max"),
        ("graph.topology beside graph",
         "  graph: [{topology: ring, pinned: [0]}, {topology: path, pinned: [0]}]\n"
         "  graph.topology: [ring, star]\n", "graph.topology"),
        ("robots[0].x beside robots",
         "  robots: [{count: 3}, {count: 4}]\n  robots[0].x: [0, 1]\n", "robots"),
        ("one variant sets graph and graph.pinned",
         "  v:\n    a: {graph: {topology: ring, pinned: [0]}, graph.pinned: [1]}\n", "graph.pinned"),
        ("a variant sets noise.seed beside seeds", "  v:\n    a: {noise.seed: 3}\nseeds: 2\n",
         "seeds")]:
    sweep_case(f"sweep: {what}", 2, sweep_file(axes), says=says)
sweep_case("sweep: a seed listed twice", 2, sweep_file("  tau_max: [0.02]\n", "seeds: [1, 1]\n"),
           says="seeds[1]")
sweep_case("sweep: an axis value listed twice", 2, sweep_file("  tau_max: [0.02, 0.02]\n"),
           says="tau_max[1]")

# every attempt of `extend` is checked before anything runs
sweep_case("sweep: extend factor 1 + 2^-52", 2,
           sweep_file("  tau_max: [0.02]\n", "extend: {factor: 1.0000000000000002, max_duration: 1}\n"),
           says="extend")
sweep_case("sweep: extend to a duration that is not whole ticks", 2,
           sweep_file("  tau_max: [0.02]\n", "extend: {factor: 2, max_duration: 0.0505}\n"),
           says="extend")
sweep_case("sweep: extend past the tick cap", 2,
           sweep_file("  tau_max: [0.02]\n", "extend: {factor: 10, max_duration: 1e7}\n"),
           says="extend")

# one sweep at a time into a folder: the lock's holder (this campaign) is named
HELD = {}


def hold_lock(d):
    os.mkdir(os.path.join(d, "sw"))
    f = open(os.path.join(d, "sw", ".sweep.lock"), "w")
    fcntl.flock(f, fcntl.LOCK_EX)
    f.write(str(os.getpid()))
    f.flush()
    HELD[d] = f


sweep_case("sweep: into a folder another sweep holds", 2, TWO, says=f"pid {os.getpid()}",
           setup=hold_lock, cleanup=lambda d: HELD.pop(d).close())


# --gather checks each run folder against its point, and sweep.json against what a sweep file
# could give
def edit_json(change):
    def edit(d):
        path = os.path.join(d, "sw", "sweep.json")
        with open(path, encoding="utf-8") as f:
            j = json.load(f)
        change(j)
        with open(path, "w", encoding="utf-8") as f:
            json.dump(j, f)
    return edit


def copy_run(d):
    import shutil
    shutil.rmtree(os.path.join(d, "sw", "runs", "0001"))
    shutil.copytree(os.path.join(d, "sw", "runs", "0000"), os.path.join(d, "sw", "runs", "0001"))


GATHER = ["sweep", "--gather", "sw", "-q", "--no-plots"]
case("gather: a value edited in sweep.json", 1, {"w.yaml": W, "robot.urdf": URDF}, args=GATHER,
     says="1 of 2 runs failed", setup=run_sweep_first(TWO, edit_json(
         lambda j: j["axes"][0].update(values=["0.02", "0.07"]))),
     check=rows_are("ok", "failed", says=("not the world of this run's point",)))
case("gather: seed -1 in sweep.json", 2, {"w.yaml": W, "robot.urdf": URDF}, args=GATHER,
     says="sweep.json", setup=run_sweep_first(sweep_file("  tau_max: [0.02]\n", "seeds: [1, 2]\n"),
                                              edit_json(lambda j: j.update(seeds=[-1, 2]))))
case("gather: a run folder copied over another point's", 1, {"w.yaml": W, "robot.urdf": URDF},
     args=GATHER, says="1 of 2 runs failed", setup=run_sweep_first(TWO, copy_run),
     check=rows_are("ok", "failed", says=("not the world of this run's point",)))
case("sweep: a run folder copied over another point's is run again", 0,
     {"w.yaml": W, "robot.urdf": URDF}, args=["sweep", "s.yaml", "--out", "sw", "-q", "--no-plots"],
     setup=run_sweep_first(TWO, copy_run), check=rows_are("ok", "ok"))


# exit codes and clean-up
def stale_temporaries(d):
    run_sweep_first(TWO)(d)
    for n in [".0001.tmp.999999999", ".0000.old.999999998", ".0000.log.999999997"]:
        os.mkdir(os.path.join(d, "sw", "runs", n))


def no_temporaries(d, text):
    left = [n for n in os.listdir(os.path.join(d, "sw", "runs")) if n.startswith(".")]
    return f"left {left}" if left else ""


case("sweep: temporaries of killed tasks are removed", 0, {"w.yaml": W, "robot.urdf": URDF},
     args=["sweep", "s.yaml", "--out", "sw", "-q", "--no-plots"], setup=stale_temporaries,
     check=no_temporaries)
case("sweep: --out under a file", 2, {"w.yaml": W, "robot.urdf": URDF, "s.yaml": TWO, "afile": "x"},
     args=["sweep", "s.yaml", "--out", "afile/sw", "-q"], says="--out")
sweep_case("sweep: a 300-character name", 2, sweep_file("  tau_max: [0.02]\n", name="n" * 300),
           out=None, says="name")
bad_world("plugin: a name that is not UTF-8", world(controller="{plugin: " + plugin("bad_name") + "}"),
          "tocsim_plugin_name")

# a video is verified, never renamed into place unplayable: ffmpeg exits 0 on a full disk
FAKE_FFMPEG = ("#!/bin/sh\n# a full disk as ffmpeg reports it: a message, a broken file, exit 0\n"
               "cat > /dev/null\nfor last; do :; done\nprintf 'not a video' > \"$last\"\n"
               "echo 'Error writing trailer: No space left on device' >&2\nexit 0\n")
FAKE_PATH = {"PATH": "@DIR@/bin:" + os.environ.get("PATH", "/usr/bin:/bin")}


def good_run(duration="0.02"):
    """setup: a good run into run/"""
    def setup(d):
        if duration != "0.02":
            with open(os.path.join(d, "w.yaml"), "w", encoding="utf-8") as f:
                f.write(world(duration=duration))
        subprocess.run([TOCSIM, "run", "w.yaml", "--out", "run", "-q"], cwd=d, check=True,
                       stdout=subprocess.DEVNULL)
    return setup


def fake_ffmpeg_after(setup):
    def both(d):
        setup(d)
        os.chmod(os.path.join(d, "bin", "ffmpeg"), 0o755)
    return both


case("plot: --out under a file", 2, {"w.yaml": W, "robot.urdf": URDF, "afile": "x"},
     args=["plot", "run", "--out", "afile/p"], says="--out", setup=good_run())
VIDEO_FILES = {"w.yaml": W, "robot.urdf": URDF, "bin/ffmpeg": FAKE_FFMPEG}
case("video: render to an ffmpeg that fails silently", 1, VIDEO_FILES, args=["render", "run", "-q"],
     says="video.mp4", setup=fake_ffmpeg_after(good_run()), env=FAKE_PATH, unchanged=True)
case("video: render --gif to an ffmpeg that fails silently", 1, VIDEO_FILES,
     args=["render", "run", "-q", "--gif", "run/a.gif"], says="a.gif",
     setup=fake_ffmpeg_after(good_run()), env=FAKE_PATH, unchanged=True)
case("video: run --video to an ffmpeg that fails silently", 1, VIDEO_FILES,
     args=["run", "w.yaml", "--out", "out", "--video", "v.mp4"], says="v.mp4",
     setup=lambda d: os.chmod(os.path.join(d, "bin", "ffmpeg"), 0o755), env=FAKE_PATH,
     stopped_run=False,
     check=lambda d, text: "v.mp4 exists" if os.path.exists(os.path.join(d, "v.mp4")) else "")
case("video: render past ulimit -f (real ffmpeg)", 1, {"w.yaml": W, "robot.urdf": URDF},
     args=["render", "run", "-q"], says="video.mp4", setup=good_run("2.0"), file_limit=20000,
     unchanged=True)

# signals: every command keeps the run-folder rule, and so does `ulimit -f` (SIGXFSZ)
def tmp_under(sub):
    return lambda d: any(".tmp." in n for n in os.listdir(os.path.join(d, sub)))


case("signal: SIGTERM to render", 1, {"w.yaml": W, "robot.urdf": URDF},
     args=["render", "run", "-q"], setup=good_run("20.0"), signal_after=signal.SIGTERM,
     signal_when=tmp_under("run"))
case("signal: SIGTERM to compare", 1, {"w.yaml": world(duration="60.0"), "robot.urdf": URDF},
     args=["compare", "w.yaml", "--out", "cmp", "-q"], signal_after=signal.SIGTERM)
case("signal: run past ulimit -f (SIGXFSZ)", 1, {"w.yaml": world(duration="1.0"), "robot.urdf": URDF},
     says="out", file_limit=20000, unchanged=True)

# a URDF that is not a differential drive is refused, naming the joints
LEFT_AT, RIGHT_AT = '<origin xyz="0 0.08 0"', '<origin xyz="0 -0.08 0"'
for what, text, says in [
        ("wheels not on one axle", urdf(RIGHT_AT, '<origin xyz="0.05 -0.08 0"'), "wheel_left_joint"),
        ("wheels at different heights", urdf(RIGHT_AT, '<origin xyz="0 -0.08 0.01"'),
         "wheel_right_joint"),
        ("left wheel toed in by 20 degrees",
         urdf(LEFT_AT + ' rpy="-1.5707963267948966 0 0"/>',
              LEFT_AT + ' rpy="-1.5707963267948966 0 0.349"/>'), "wheel_left_joint"),
        ("left joint on the right side",
         URDF.replace(LEFT_AT, "@L@").replace(RIGHT_AT, LEFT_AT).replace("@L@", RIGHT_AT),
         "wheel_left_joint")]:
    bad_urdf(f"urdf: {what}", text, says)

# plugins: faults in the process are caught naming plugin and tick; messages can be isolated
for mode, says in [("crashes", "signal 11"), ("aborts", "signal 6")]:
    case(f"plugin: {mode} in the process", 1,
         {"w.yaml": world(controller="{plugin: " + plugin(mode) + "}"), "robot.urdf": URDF},
         says="crashed in tocsim_plugin_compute at tick 10")
case("good: a plugin that sends messages, isolated", 0,
     {"w.yaml": world(controller="{plugin: " + os.path.join(PLUGINS, "librelay_plugin.so") +
                      ", isolate: true}"), "robot.urdf": URDF})

# --- and the good ones, so the checks themselves are seen to pass ------------------------------
case("good: ideal run", 0, {"w.yaml": W, "robot.urdf": URDF})
case("good: bullet run", 0, {"w.yaml": world(engine="bullet"), "robot.urdf": URDF})


# --- the checks ------------------------------------------------------------------------------
def listing(d):
    out = []
    for root, dirs, files in os.walk(d):
        for n in dirs + files:
            out.append(os.path.relpath(os.path.join(root, n), d))
    return sorted(out)


def complete_folder(out, expect):
    """'' if `out` is a whole run folder (with an anomaly block when it stopped), else what is
    wrong with it."""
    for n in ["summary.json", "trace.csv", "world.yaml", "robot.urdf"]:
        if not os.path.isfile(os.path.join(out, n)):
            return f"no {n}"
    try:
        with open(os.path.join(out, "summary.json"), encoding="utf-8") as f:
            s = json.load(f)
    except ValueError as e:
        return f"summary.json is not JSON: {e}"
    with open(os.path.join(out, "trace.csv"), "rb") as f:
        trace = f.read()
    if not trace.endswith(b"\n"):
        return "trace.csv does not end in a whole row"
    if "anomaly" not in s:
        return "summary.json has no anomaly key"
    if (s["anomaly"] is None) != (expect == 0):
        return f"summary.json's anomaly is {s['anomaly']} after exit {expect}"
    return ""


def run_case(c):
    d = tempfile.mkdtemp(prefix="tocsim-hostile-")
    for n, text in c["files"].items():
        p = os.path.join(d, n)
        os.makedirs(os.path.dirname(p), exist_ok=True)
        with open(p, "wb") as f:
            f.write(text if isinstance(text, bytes) else text.encode("utf-8"))
    if c["setup"]:
        c["setup"](d)
    before = listing(d)
    args = c["args"] or ["run", "w.yaml", "--out", "out"]
    if c["args"] is None or ("run" == args[0] and "--out" not in args):
        args = args + (["--out", "out"] if "--out" not in args else [])
    start = time.monotonic()
    env = dict(os.environ, **(c["env"] or {}))
    env["PATH"] = env["PATH"].replace("@DIR@", d)
    limit = c["file_limit"]
    preexec = (lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))) if limit else None
    p = subprocess.Popen([TOCSIM, *args, "-q"] if args[0] == "run" else [TOCSIM, *args], cwd=d,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env,
                         preexec_fn=preexec)
    hang = False
    if c["signal_after"]:
        ready = c["signal_when"] or (
            lambda d: os.path.exists(d) and any(".staging." in n for n in os.listdir(d)))
        while not ready(d):
            if p.poll() is not None or time.monotonic() - start > TIMEOUT_S:
                break
            time.sleep(0.01)
        p.send_signal(c["signal_after"])
    try:
        output, _ = p.communicate(timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        p.kill()
        output, _ = p.communicate()
        hang = True
    text = output.decode("utf-8", "replace")
    after = listing(d)
    problems = {}
    if hang:
        problems["hang"] = f"no exit within {TIMEOUT_S} s"
    elif p.returncode < 0 or p.returncode not in (0, 1, 2) or "internal error" in text:
        problems["crash"] = f"exit {p.returncode}"
    elif p.returncode != c["expect"]:
        problems["exit"] = f"exit {p.returncode}, expected {c['expect']}"
    if c["says"] and p.returncode == c["expect"] and c["expect"] != 0 and c["says"] not in text:
        problems["message"] = f"the message does not mention '{c['says']}'"
    stray = [n for n in after if (".tmp." in n or ".staging." in n or n.endswith(".lock"))
             and n not in before]
    if stray:
        problems["partial"] = f"left {stray}"
    elif p.returncode == 2 or c["signal_after"] or c["unchanged"]:
        if after != before:
            problems["partial"] = f"wrote {sorted(set(after) - set(before))}"
    elif p.returncode in (0, 1) and args[0] == "run":
        why = complete_folder(os.path.join(d, "out"), p.returncode if c["stopped_run"] else 0)
        if why:
            problems["partial"] = why
    if c["check"] and not hang and p.returncode == c["expect"]:
        why = c["check"](d, text)
        if why:
            problems["result"] = why
    if c["cleanup"]:
        c["cleanup"](d)
    subprocess.run(["chmod", "-R", "u+w", d])
    subprocess.run(["rm", "-rf", d])
    first = text.strip().splitlines()[0] if text.strip() else ""
    return problems, first


def main():
    counts = dict(crash=0, hang=0, partial=0, exit=0, message=0, result=0)
    for c in CASES:
        problems, first = run_case(c)
        for k in problems:
            counts[k] += 1
        mark = "ok  " if not problems else "FAIL"
        print(f"{mark} {c['name']}: {first[:150]}")
        for k, v in problems.items():
            print(f"       {k}: {v}")
    print(f"\n{len(CASES)} cases: {counts['crash']} crashes, {counts['hang']} hangs, "
          f"{counts['partial']} partial outputs, {counts['exit']} wrong exit codes, "
          f"{counts['message']} messages that do not name what is wrong, "
          f"{counts['result']} wrong results")
    return 1 if any(counts.values()) else 0


if __name__ == "__main__":
    sys.exit(main())
