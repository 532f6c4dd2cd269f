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
codes, unhelpful messages); exits 1 if any count but the first is not 0.
"""
import json
import os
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
         unchanged=False, cleanup=None):
    """files: {name: text or bytes}; args: the command line after `tocsim` (default: run w.yaml);
    says: a substring the error output must hold (the file, key or flag it is about)."""
    CASES.append(dict(name=name, expect=expect, files=files, args=args, says=says, setup=setup,
                      signal_after=signal_after, unchanged=unchanged, cleanup=cleanup))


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
    p = subprocess.Popen([TOCSIM, *args, "-q"] if args[0] == "run" else [TOCSIM, *args], cwd=d,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    hang = False
    if c["signal_after"]:
        while not os.path.exists(d) or not any(".staging." in n for n in os.listdir(d)):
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
    stray = [n for n in after if ".tmp." in n or ".staging." in n or n.endswith(".lock")]
    if stray:
        problems["partial"] = f"left {stray}"
    elif p.returncode == 2 or c["signal_after"] or c["unchanged"]:
        if after != before:
            problems["partial"] = f"wrote {sorted(set(after) - set(before))}"
    elif p.returncode in (0, 1) and args[0] == "run":
        why = complete_folder(os.path.join(d, "out"), p.returncode)
        if why:
            problems["partial"] = why
    if c["cleanup"]:
        c["cleanup"](d)
    subprocess.run(["chmod", "-R", "u+w", d])
    subprocess.run(["rm", "-rf", d])
    first = text.strip().splitlines()[0] if text.strip() else ""
    return problems, first


def main():
    counts = dict(crash=0, hang=0, partial=0, exit=0, message=0)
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
          f"{counts['message']} messages that do not name what is wrong")
    return 1 if any(counts.values()) else 0


if __name__ == "__main__":
    sys.exit(main())
