"""tocsim.Simulation: the step loop."""
import numpy as np
import pytest

import tocsim
from conftest import SOURCE_DIR, tocsim_run, write_world

NOISY = {"duration:": "duration: 0.3",
         "graph:": "graph: {topology: ring, pinned: [0]}\nnoise: {seed: 7, speed_std: 0.01, torque_std: 0.001}"}


def replay(sim, trace):
    """Steps `sim` with the torques and gains a run logged, one tick after the other."""
    k = 0
    while not sim.done:
        sim.step(np.stack([trace["tauR"][k], trace["tauL"][k]], axis=1), trace["alpha"][k])
        k += 1
    return k


def test_step_loop_gives_the_same_trace_bytes_as_tocsim_run(tmp_path):
    # noise on the speeds and torques, so ticks, draws and the clamp must line up exactly
    world = write_world(tmp_path / "w.yaml", NOISY)
    assert tocsim_run("run", world, "--out", tmp_path / "cli", "-q").returncode == 0
    logged = tocsim.read_run(tmp_path / "cli")
    sim = tocsim.Simulation(tocsim.load_world(str(world)), out=str(tmp_path / "py"))
    assert replay(sim, logged.trace) == 301
    cli_trace = (tmp_path / "cli" / "trace.csv").read_bytes()
    assert (tmp_path / "py" / "trace.csv").read_bytes() == cli_trace
    mine, theirs = sim.summary(), logged.summary
    assert mine.pop("law") == "python" and theirs.pop("law") == "timeopt"
    assert mine == theirs


def test_wheel_speeds_is_a_read_only_view_that_follows_the_run(six):
    sim = tocsim.Simulation(tocsim.load_world(six, set={"duration": 0.01}))
    q = sim.wheel_speeds
    assert q.shape == (6, 2) and not q.flags.writeable and not q.flags.owndata
    with pytest.raises(ValueError):
        q[0, 0] = 1.0
    before = q.copy()
    sim.step(np.full((6, 2), 0.01))
    assert sim.tick == 1 and sim.t == pytest.approx(0.001)
    assert np.all(q != before)  # the same array, now at tick 1
    np.testing.assert_array_equal(q, sim.wheel_speeds)


def test_zero_torque_rolls_each_robot_on_its_circle(six):
    w = tocsim.load_world(six, set={"duration": 0.2})
    sim = tocsim.Simulation(w)
    start = sim.poses.copy()  # a view that follows the run: keep tick 0
    q0 = np.array(sim.wheel_speeds)
    while not sim.done:
        sim.step(np.zeros((6, 2)))
    np.testing.assert_array_equal(sim.wheel_speeds, q0)
    # constant v, omega from yaw 0: x = x0 + v/w sin(w T), y = y0 + v/w (1 - cos(w T))
    T = 0.2
    for i in range(6):
        x0, y0, _, v, om = start[i]
        x, y = sim.poses[i, :2]
        if om == 0:
            assert (x, y) == pytest.approx((x0 + v * T, y0), abs=1e-9)
        else:
            assert (x, y) == pytest.approx((x0 + v / om * np.sin(om * T),
                                            y0 + v / om * (1 - np.cos(om * T))), abs=1e-9)


def test_the_clamp_is_reported(six):
    w = tocsim.load_world(six, set={"duration": 0.01})
    sim = tocsim.Simulation(w)
    tau = np.zeros((6, 2))
    tau[2] = [3 * w.tau_max, -3 * w.tau_max]
    assert sim.step(tau) == 2
    assert sim.step(np.zeros((6, 2))) == 0
    while not sim.done:
        sim.step(np.zeros((6, 2)))
    assert sim.summary()["max_abs_torque"] == w.tau_max


def test_error_is_the_runs_E(six):
    w = tocsim.load_world(six, set={"duration": 0.01})
    sim = tocsim.Simulation(w)
    E0 = sim.error
    q, q_r = sim.wheel_speeds, sim.reference
    assert E0 == np.abs(q - q_r).max()  # no noise: measured = true speeds
    while not sim.done:
        sim.step(np.zeros((6, 2)))
    assert sim.summary()["E0"] == E0


def test_bad_steps_raise_and_leave_the_run_where_it_was(six):
    sim = tocsim.Simulation(tocsim.load_world(six, set={"duration": 0.002}))
    with pytest.raises(tocsim.WorldError, match=r"shape \(6,\), expected \(6, 2\)"):
        sim.step(np.zeros(6))
    bad = np.zeros((6, 2))
    bad[4, 0] = np.inf
    with pytest.raises(tocsim.WorldError, match="robot 4"):
        sim.step(bad)
    assert sim.tick == 0
    with pytest.raises(tocsim.SimulationError, match="not over"):
        sim.summary()
    for _ in range(3):
        sim.step(np.zeros((6, 2)))
    assert sim.done
    with pytest.raises(tocsim.SimulationError, match="over"):
        sim.step(np.zeros((6, 2)))
    summary, trace = sim.result()
    assert trace["t"].shape == (3, 6)


def test_a_simulation_dropped_mid_run_ends_cleanly(six, tmp_path):
    sim = tocsim.Simulation(tocsim.load_world(six), out=str(tmp_path / "r"))
    sim.step(np.zeros((6, 2)))
    del sim  # the worker is told to stop; nothing is written
    assert not (tmp_path / "r" / "summary.json").exists()
    assert not (tmp_path / "r" / "trace.csv").exists()


def test_with_a_formation_references_are_each_robots_and_error_and_observation_use_them():
    # wedge_figure8: every slot's reference differs from q_r and from the others'
    path = str(SOURCE_DIR / "worlds" / "formation" / "wedge_figure8.yaml")
    sim = tocsim.Simulation(tocsim.load_world(path, set={"duration": 0.02}))
    n = 6
    for _ in range(10):
        refs = np.array(sim.references)
        assert refs.shape == (n, 2)
        assert not np.allclose(refs, sim.reference)  # not q_r for all
        # no noise in this world: the measured speeds are the true ones error() uses
        assert sim.error == pytest.approx(np.abs(np.array(sim.wheel_speeds) - refs).max(),
                                          rel=1e-12)
        sim.step(np.zeros((n, 2)))
    env = tocsim.ConsensusEnv(path, set={"duration": 0.02})
    obs, _ = env.reset(seed=1)
    assert np.array_equal(obs, np.array(env._sim.wheel_speeds) - np.array(env._sim.references))
