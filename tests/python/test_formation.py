"""A Python controller with poses (the keyword arguments pose, q_ref, qdot_ref, leader): the
formation layer of ALGORITHM.md section 9 re-implemented in Python gives the built-in bytes."""
import ctypes
import ctypes.util
import json
import math

import numpy as np

import tocsim
from conftest import SOURCE_DIR

# libm's hypot itself: CPython's math.hypot is its own algorithm (not libm's), and the host's
# slot speed is std::hypot; every other function below is math's thin wrapper over libm
_LIBM = ctypes.CDLL(ctypes.util.find_library("m"))
_LIBM.hypot.restype = ctypes.c_double
_LIBM.hypot.argtypes = [ctypes.c_double, ctypes.c_double]

WORLD = f"""name: formation-python
robot: {SOURCE_DIR / 'models' / 'burger' / 'burger.urdf'}
engine: ideal
tau_max: 0.02
duration: 2.0
dt: 0.001
reference: {{v: 0.2, omega: 0.3}}
controller: {{law: timeopt-local}}
graph: {{topology: path, pinned: [0]}}
formation: {{shape: {{kind: wedge, spacing: 0.4}}, damping: 0.7, v_min: 0.05}}
noise: {{seed: 5, speed_std: 0.01, pose_std: [0.002, 0.004]}}
robots:
  - {{x: 0.0, y: 0.0, yaw: 0.0}}
  - {{x: -0.45, y: 0.40, yaw: 0.3}}
  - {{x: -0.15, y: -0.45, yaw: -0.3}}
  - {{x: -0.75, y: 0.45, yaw: 0.0}}
  - {{x: -0.50, y: -0.80, yaw: 0.4}}
  - {{x: -1.05, y: 0.95, yaw: -0.4}}
"""


def slot_of(leader, d):
    """model::SlotOf (SlotMotionOf, then SlotAt): (x, y, yaw, v, omega, cos yaw, sin yaw) of the
    point d of the leader's rigid body."""
    lx, ly, lyaw, lv, lw = leader
    c, s = math.cos(lyaw), math.sin(lyaw)
    vx = lv - lw * d[1]
    vy = lw * d[0]
    v = _LIBM.hypot(vx, vy)
    heading = math.atan2(vy, vx) if v > 0.0 else 0.0
    ch, sh = math.cos(heading), math.sin(heading)
    x = lx + c * d[0] - s * d[1]
    y = ly + s * d[0] + c * d[1]
    yaw = lyaw + heading if v > 0.0 else lyaw
    return x, y, yaw, v, lw, c * ch - s * sh, s * ch + c * sh


def saturate(x):
    """control::Saturate: x / sqrt(1 + x^2)."""
    return x / math.sqrt(1.0 + x * x)


def track_slot(f, slot, pose):
    """control::TrackSlot: the Kanayama tracker's [wR*, wL*] onto `slot` from `pose`."""
    sx, sy, _, sv, sw, scos, ssin = slot
    c, s = math.cos(pose[2]), math.sin(pose[2])
    dx, dy = sx - pose[0], sy - pose[1]
    e_x = c * dx + s * dy
    e_y = -s * dx + c * dy
    cos_e = scos * c + ssin * s
    sin_e = ssin * c - scos * s
    v = f["v_min"] if sv < f["v_min"] else sv
    k_x = 2.0 * f["damping"] * f["bandwidth"]
    k_yaw = 2.0 * f["damping"] * f["bandwidth"] / v
    k_y = f["bandwidth"] * f["bandwidth"] / (v * v)
    v_c = sv * cos_e + f["v_bound"] * saturate(k_x * e_x / f["v_bound"])
    w_c = sw + f["w_bound"] * saturate(sv * (k_y * e_y + k_yaw * sin_e) / f["w_bound"])
    return (v_c + f["b"] * w_c) / f["r"], (v_c - f["b"] * w_c) / f["r"]


def formation_timeopt_local(world, summary):
    """timeopt-local in a formation with its own plan from the leader and the poses, scalar by
    scalar in the built-in's order; the resolved parameters come from the built-in's summary."""
    n = world.n_robots
    p, fs = summary["params"], summary["formation"]
    c1, c2 = p["c1"], p["c2"]
    f = {"r": p["r"], "b": p["b"], "damping": 0.7, "v_min": 0.05, "bandwidth": fs["bandwidth"],
         "v_bound": fs["v_bound"], "w_bound": fs["w_bound"]}
    offsets = fs["offsets"]
    k, tau_max, alpha_max = summary["gain"], summary["tau_max"], summary["alpha_max"]
    dt = summary["dt"]
    pinned = world.graph["pinned"].tolist()
    inn = [[] for _ in range(n)]
    for i, j in world.graph["edges"].tolist():  # j receives i
        inn[j].append(i)
    inn = [sorted(x) for x in inn]
    prev = []  # q* of the previous tick
    seen = {}

    def law(t, q, q_r, *, pose, q_ref, qdot_ref, leader):
        q, pose, lead = q.tolist(), pose.tolist(), leader.tolist()
        qs = [track_slot(f, slot_of(lead, offsets[i]), pose[i]) for i in range(n)]
        qd = [((a[0] - b[0]) / dt, (a[1] - b[1]) / dt) for a, b in zip(qs, prev)] if prev else \
            [(0.0, 0.0)] * n
        prev[:] = qs
        # the plan agrees with the host's, and the host's is what the keyword arguments carry
        seen["max_q_ref_diff"] = max(seen.get("max_q_ref_diff", 0.0),
                                     float(np.max(np.abs(np.array(qs) - q_ref))),
                                     float(np.max(np.abs(np.array(qd) - qdot_ref))))
        tau, alpha = np.zeros((n, 2)), np.zeros(n)
        for i in range(n):
            eR, eL = q[i][0] - qs[i][0], q[i][1] - qs[i][1]
            sR, sL = (eR, eL) if pinned[i] else (0.0, 0.0)
            for j in inn[i]:
                sR += eR - (q[j][0] - qs[j][0])
                sL += eL - (q[j][1] - qs[j][1])
            uR, uL = -k * sR, -k * sL
            t0R, t0L = c1 * uR + c2 * uL, c2 * uR + c1 * uL
            peak = max(abs(t0R), abs(t0L))
            a = min(tau_max / peak, alpha_max) if peak > 0.0 else alpha_max
            tau[i, 0] = (c1 * qd[i][0] + c2 * qd[i][1]) + (0.0 if t0R == 0.0 else a * t0R)
            tau[i, 1] = (c2 * qd[i][0] + c1 * qd[i][1]) + (0.0 if t0L == 0.0 else a * t0L)
            alpha[i] = a
        return tau, alpha

    return law, seen


def test_a_controller_with_poses_gives_the_builtin_bytes(tmp_path):
    path = tmp_path / "world.yaml"
    path.write_text(WORLD)
    w = tocsim.load_world(str(path))
    builtin = tocsim.run(w, out=tmp_path / "builtin")
    law, seen = formation_timeopt_local(w, builtin.summary)
    mine = tocsim.run(w, controller=law, out=tmp_path / "python")
    assert mine.summary["law"] == "python"
    # not a trivial run: the robots started off their slots
    assert builtin.summary["formation"]["max_error_m"] > 0.1
    assert seen["max_q_ref_diff"] == 0.0
    # the in-memory trace has the formation's columns, as trace.csv does
    for column in ("sx", "sy", "syaw", "wR_ref", "wL_ref"):
        assert builtin.trace[column].shape == builtin.trace["x"].shape
    assert (tmp_path / "python" / "trace.csv").read_bytes() == \
        (tmp_path / "builtin" / "trace.csv").read_bytes()
    ours = json.loads((tmp_path / "python" / "summary.json").read_text())
    theirs = json.loads((tmp_path / "builtin" / "summary.json").read_text())
    assert ours.pop("law") == "python" and theirs.pop("law") == "timeopt-local"
    assert ours == theirs
    text = (tmp_path / "python" / "summary.json").read_text()
    assert text.replace('"law": "python"', '"law": "timeopt-local"') == \
        (tmp_path / "builtin" / "summary.json").read_text()


def test_poses_come_without_a_formation_and_the_plan_is_none(six):
    w = tocsim.load_world(six, set={"duration": 0.002})
    got = []

    def law(t, q, q_r, **kwargs):
        got.append(kwargs)
        return np.zeros((w.n_robots, 2))

    tocsim.run(w, controller=law)
    assert sorted(got[0]) == ["leader", "pose", "q_ref", "qdot_ref"]
    assert got[0]["pose"].shape == (w.n_robots, 3)
    assert got[0]["q_ref"] is None and got[0]["qdot_ref"] is None and got[0]["leader"] is None


def test_only_the_keywords_a_controller_names_are_passed(six):
    w = tocsim.load_world(six, set={"duration": 0.002})
    got = []

    def law(t, q, q_r, pose):
        got.append(pose)
        return np.zeros((w.n_robots, 2))

    tocsim.run(w, controller=law)
    assert len(got) == 3 and got[0].shape == (w.n_robots, 3)
