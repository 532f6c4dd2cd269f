"""tocsim.load_world, tocsim.run, tocsim.read_run and the errors (tests/python mirrors python/)."""
import json

import numpy as np
import pytest

import tocsim
from conftest import SOURCE_DIR, tocsim_run, write_world

SHORT = {"duration": 0.3}


def test_load_world_applies_settings_before_checking(six):
    w = tocsim.load_world(six, set={"tau_max": 0.05, "graph.topology": "ring"})
    assert (w.n_robots, w.tau_max, w.dt, w.ticks) == (6, 0.05, 0.001, 2000)
    # an undirected ring of 6: 12 directed edges, each robot hears its two neighbours
    assert w.graph["edges"].shape == (12, 2)
    H = w.graph["H"]
    # H = L + diag(p): every row of L sums to zero, so H's rows sum to the pinned flags
    np.testing.assert_array_equal(H.sum(axis=1), w.graph["pinned"].astype(float))
    np.testing.assert_array_equal(np.diag(H), [3, 2, 2, 2, 2, 2])


def test_params_follow_paper_eq_10(six):
    p = tocsim.load_world(six).params
    r, m, J, b = p["r"], p["m"], p["J"], p["b"]
    assert p["c1"] == pytest.approx(r * r * m / 4 + r * r * J / (4 * b * b), rel=1e-12)
    assert p["c2"] == pytest.approx(r * r * m / 4 - r * r * J / (4 * b * b), rel=1e-12)


def test_a_heterogeneous_team_gives_each_robots_own_parameters(six):
    w = tocsim.load_world(six, set={"robots[1].mass_scale": 2.0, "robots[2].tau_max": 0.01})
    base, p1 = w.params, w.robot_params(1)
    assert p1["m"] == pytest.approx(2 * base["m"], rel=1e-15)
    assert p1["c1"] == pytest.approx(2 * base["c1"], rel=1e-12)
    assert w.robot_params(0) == base
    assert (w.robot_tau_max(2), w.robot_tau_max(0)) == (0.01, w.tau_max)
    with pytest.raises(tocsim.WorldError, match="robot 6 is not one of the 6 robots"):
        w.robot_params(6)


def test_run_in_memory_writes_nothing_and_matches_the_command_line(tmp_path, monkeypatch):
    world = write_world(tmp_path / "w.yaml", {"duration:": "duration: 0.3"})
    monkeypatch.chdir(tmp_path)
    r = tocsim.run(tocsim.load_world(str(world)), law="timeopt")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["w.yaml"]
    assert r.trace["wR"].shape == (301, 6)
    assert tocsim_run("run", world, "--out", tmp_path / "cli", "-q").returncode == 0
    cli = tocsim.read_run(tmp_path / "cli")
    assert r.summary == cli.summary
    assert sorted(r.trace) == sorted(cli.trace)
    for name, column in cli.trace.items():
        # shortest round-trip decimals: the file holds exactly the numbers the run had
        np.testing.assert_array_equal(r.trace[name], column, err_msg=name)


def test_run_into_a_folder_writes_what_tocsim_run_writes(tmp_path):
    world = write_world(tmp_path / "w.yaml", {"duration:": "duration: 0.3"})
    tocsim.run(tocsim.load_world(str(world)), out=tmp_path / "py")
    assert tocsim_run("run", world, "--out", tmp_path / "cli", "-q").returncode == 0
    for name in ("trace.csv", "summary.json"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()


def consensus_law(world):
    """The paper's baseline (eq. 20, alpha = 1, qdot_r = 0) in numpy."""
    p, H, k = world.params, world.graph["H"], 1.0
    C = np.array([[p["c1"], p["c2"]], [p["c2"], p["c1"]]])

    def law(t, q, q_r):
        return (C @ (-k * (H @ (q - q_r))).T).T

    return law


def test_python_law_matches_the_builtin_law(six):
    w = tocsim.load_world(six, set={"controller.gain": 1.0, "duration": 0.5})
    builtin = tocsim.run(w, law="consensus")
    mine = tocsim.run(w, controller=consensus_law(w))
    assert mine.summary["law"] == "python"
    # the same law, summed in another order: equal to rounding, the same convergence to a tick
    np.testing.assert_allclose(mine.trace["tauR"], builtin.trace["tauR"], rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(mine.trace["wL"], builtin.trace["wL"], rtol=1e-9, atol=1e-12)


def test_zero_torque_keeps_wheel_speeds(six):
    w = tocsim.load_world(six, set=SHORT)
    r = tocsim.run(w, controller=lambda t, q, q_r: np.zeros((6, 2)))
    # the ideal model with no torque: qdot = C^-1 tau = 0 exactly
    np.testing.assert_array_equal(r.trace["wR"], np.broadcast_to(r.trace["wR"][0], (301, 6)))
    assert r.summary["max_abs_torque"] == 0.0


def read_anomaly(out):
    return json.loads((out / "summary.json").read_text())["anomaly"]


def test_wrong_shape_raises_naming_the_tick_and_writes_the_run_up_to_it(six, tmp_path):
    w = tocsim.load_world(six, set=SHORT)
    with pytest.raises(tocsim.SimulationError, match=r"tick 0 .*shape \(6,\), expected \(6, 2\)"):
        tocsim.run(w, controller=lambda t, q, q_r: np.zeros(6), out=tmp_path / "out")
    # a run-time stop (README: what a run leaves behind): the folder, with no tick in the trace
    a = read_anomaly(tmp_path / "out")
    assert (a["kind"], a["tick"], a["robot"]) == ("controller", 0, None)
    assert (tmp_path / "out" / "trace.csv").read_text().count("\n") == 1  # the header alone


def test_nan_raises_naming_the_tick_and_robot(six, tmp_path):
    w = tocsim.load_world(six, set=SHORT)

    def law(t, q, q_r):
        tau = np.zeros((6, 2))
        if t >= 0.005 - 1e-12:
            tau[3, 1] = np.nan
        return tau

    with pytest.raises(tocsim.SimulationError, match=r"tick 5 .*robot 3.*tauL = nan"):
        tocsim.run(w, controller=law, out=tmp_path / "out")
    a = read_anomaly(tmp_path / "out")
    assert (a["kind"], a["tick"], a["robot"]) == ("controller", 5, 3)
    # ticks 0..4 of the 6 robots after the header
    assert (tmp_path / "out" / "trace.csv").read_text().count("\n") == 1 + 5 * 6


def test_the_laws_own_exception_propagates(six):
    def law(t, q, q_r):
        raise KeyError("my bug")

    with pytest.raises(KeyError, match="my bug"):
        tocsim.run(tocsim.load_world(six, set=SHORT), controller=law)


def test_world_error_carries_file_line_key_and_the_cli_message(tmp_path):
    world = write_world(tmp_path / "bad.yaml", {"dt:": "dt: -0.001"})
    with pytest.raises(tocsim.WorldError) as caught:
        tocsim.load_world(str(world))
    e = caught.value
    assert (e.file, e.line, e.key) == (str(world), 6, "dt")
    cli = tocsim_run("run", world, "--out", tmp_path / "out")
    assert cli.returncode == 2
    assert str(e) == cli.stderr.strip()
    assert isinstance(e, ValueError)


def test_a_setting_is_checked_like_the_file(six):
    with pytest.raises(tocsim.WorldError, match="topolgy") as caught:
        tocsim.load_world(six, set={"graph.topolgy": "ring"})
    assert caught.value.key == "graph.topolgy"
    with pytest.raises(tocsim.WorldError, match="tau_max"):
        tocsim.load_world(six, set={"tau_max": -1})


def test_unknown_law_and_engine_are_world_errors(six):
    w = tocsim.load_world(six, set=SHORT)
    with pytest.raises(tocsim.WorldError, match="unknown law 'fast'"):
        tocsim.run(w, law="fast")
    with pytest.raises(tocsim.WorldError, match="unknown engine 'mujoco'"):
        tocsim.run(w, engine="mujoco")


def test_read_run_has_bullet_slip_columns(six, tmp_path):
    w = tocsim.load_world(six, set={"duration": 0.05})
    tocsim.run(w, engine="bullet", out=tmp_path / "b")
    r = tocsim.read_run(tmp_path / "b")
    assert r.summary["engine"] == "bullet"
    assert r.trace["slipR"].shape == r.trace["slipL"].shape == (51, 6)
    assert "slip" in r.summary


def test_read_run_names_the_broken_line(six, tmp_path):
    tocsim.run(tocsim.load_world(six, set={"duration": 0.01}), out=tmp_path / "r")
    trace = tmp_path / "r" / "trace.csv"
    lines = trace.read_text().splitlines()
    lines[3] = lines[3].replace(",", ",abc,", 1)
    trace.write_text("\n".join(lines) + "\n")
    with pytest.raises(tocsim.WorldError) as caught:
        tocsim.read_run(tmp_path / "r")
    assert caught.value.line == 4
    with pytest.raises(tocsim.WorldError, match="summary.json"):
        tocsim.read_run(tmp_path / "nothing")
