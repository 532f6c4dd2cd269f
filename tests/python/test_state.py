"""The Python API's state, pickling, world sources and batched rollouts."""
import multiprocessing
import pathlib
import pickle

import numpy as np
import pytest

import tocsim
from conftest import SIX, SOURCE_DIR

NOISY = {"duration": 0.2, "noise.speed_std": 0.01, "noise.seed": 4}


def drive(sim, steps, scale=1.0):
    for k in range(steps):
        sim.step(scale * np.sin(0.1 * k + np.arange(12).reshape(6, 2)) * sim.world.tau_max)


def finish(sim):
    while not sim.done:
        sim.step(np.zeros((6, 2)))
    return sim.result()


def test_a_copy_branches_the_run_bit_for_bit():
    w = tocsim.load_world(SIX, set=NOISY)
    a = tocsim.Simulation(w)
    drive(a, 50)
    b = a.copy()
    assert b.tick == a.tick == 50
    np.testing.assert_array_equal(np.array(b.wheel_speeds), np.array(a.wheel_speeds))
    np.testing.assert_array_equal(np.array(b.poses), np.array(a.poses))
    # the same torques from here: the same run; other torques: another
    ra, rb = finish(a), finish(b)
    assert ra[0] == rb[0]
    for k in ra[1]:
        np.testing.assert_array_equal(ra[1][k], rb[1][k])
    c = tocsim.Simulation.from_state({**a.get_state(), "steps": a.get_state()["steps"][:50]})
    drive(c, 10, scale=-1.0)
    assert not np.array_equal(np.array(c.wheel_speeds), np.array(b.wheel_speeds))


def test_world_and_simulation_pickle():
    w = tocsim.load_world(SIX, set=NOISY)
    w2 = pickle.loads(pickle.dumps(w))
    assert w2.source_text == w.source_text and w2.n_robots == 6 and w2.tau_max == w.tau_max
    assert tocsim.run(w2).summary == tocsim.run(w).summary
    sim = tocsim.Simulation(w)
    drive(sim, 30)
    sim2 = pickle.loads(pickle.dumps(sim))
    assert sim2.tick == 30
    assert finish(sim2)[0] == finish(sim)[0]


def _convergence(world):
    return tocsim.run(world, law="timeopt").summary["convergence_time"]


def test_a_world_crosses_to_another_process():
    w = tocsim.load_world(SIX, set={"duration": 0.5})
    ctx = multiprocessing.get_context("spawn")
    with ctx.Pool(1) as pool:
        assert pool.map(_convergence, [w]) == [_convergence(w)]


def test_poses_is_a_read_only_view_that_follows_the_run():
    sim = tocsim.Simulation(tocsim.load_world(SIX, set={"duration": 0.1}))
    poses = sim.poses
    assert poses.shape == (6, 5) and not poses.flags.writeable
    with pytest.raises(ValueError):
        poses[0, 0] = 1.0
    before = poses.copy()
    sim.step(np.full((6, 2), sim.world.tau_max))
    assert not np.array_equal(before, poses)  # the same view, new values
    # x of robot 0 is the true pose: matches the trace's first samples after the run
    x_now = float(poses[0, 0])
    r = finish(sim)
    assert r[1]["x"][1, 0] == x_now


def test_load_world_from_a_path_a_dict_and_yaml_text():
    path = pathlib.Path(SIX)
    w_path = tocsim.load_world(path)
    text = path.read_text()
    w_text = tocsim.parse_world(text, base=str(path.parent))
    assert w_text.source_text == w_path.source_text or w_text.n_robots == w_path.n_robots
    assert tocsim.run(w_text).summary["convergence_time"] == \
        tocsim.run(w_path).summary["convergence_time"]
    import yaml
    as_dict = yaml.safe_load(text)
    w_dict = tocsim.load_world(as_dict, base=str(path.parent))
    assert tocsim.run(w_dict).summary["convergence_time"] == \
        tocsim.run(w_path).summary["convergence_time"]


def test_errors_in_yaml_text_and_dicts_name_the_line():
    import json
    import yaml
    lines = pathlib.Path(SIX).read_text().splitlines()
    at = next(i for i, l in enumerate(lines) if l.startswith("tau_max:"))
    lines[at] = "tau_max: -1"
    with pytest.raises(tocsim.WorldError) as e:
        tocsim.parse_world("\n".join(lines) + "\n", base=str(SOURCE_DIR / "worlds"))
    assert e.value.line == at + 1 and e.value.key == "tau_max"
    assert str(e.value).startswith(f"{SOURCE_DIR / 'worlds' / '<string>'}:{at + 1}: error: tau_max")
    world = yaml.safe_load(pathlib.Path(SIX).read_text())
    world["tau_max"] = -1
    key_line = next(i for i, l in enumerate(json.dumps(world, indent=1).splitlines())
                    if l.strip().startswith('"tau_max"')) + 1
    with pytest.raises(tocsim.WorldError) as e:
        tocsim.load_world(world, base=str(SOURCE_DIR / "worlds"))
    assert "<dict>" in e.value.file and e.value.line == key_line and e.value.key == "tau_max"


def test_rollout_on_all_cores_equals_one_run_each():
    w = tocsim.load_world(SIX, set={"duration": 0.3})
    vs = [{"robots[0].v": v} for v in (0.0, 0.05, 0.1, 0.15)]
    summaries, traces = tocsim.rollout(w, law="timeopt", settings=vs)
    assert traces["wR"].shape == (4, w.ticks + 1, 6)
    for s, t, v in zip(range(4), range(4), vs):
        one = tocsim.run(tocsim.load_world(SIX, set={"duration": 0.3, **v}), law="timeopt")
        assert summaries[s]["convergence_time"] == one.summary["convergence_time"]
        np.testing.assert_array_equal(traces["wR"][t], one.trace["wR"])
    # the thread count never changes a result
    again, _ = tocsim.rollout(w, law="timeopt", settings=vs, threads=1, trace=False)
    assert [s["convergence_time"] for s in again] == [s["convergence_time"] for s in summaries]
    with pytest.raises(tocsim.WorldError):
        tocsim.rollout(w, settings=[{"tau_max": -1}])


def test_docstrings_name_every_law_and_keyword():
    import inspect
    doc = tocsim.run.__doc__
    for law in ("consensus", "timeopt", "timeopt-local", "relay"):
        assert f'"{law}"' in doc
    for name in inspect.signature(tocsim.run).parameters:
        assert f"{name}:" in doc, name
    for name in inspect.signature(tocsim.rollout).parameters:
        assert f"{name}" in tocsim.rollout.__doc__, name
