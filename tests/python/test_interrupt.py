"""Ctrl-C and threads: KeyboardInterrupt stops a run and writes nothing; two threads stepping one
Simulation get an error, never an abort."""
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import tocsim
from conftest import SIX


def leftovers(folder):
    """Everything in `folder` (hidden staging folders and lock files included)."""
    return sorted(os.listdir(folder))


def test_ctrl_c_stops_a_built_in_law_run_and_writes_nothing(tmp_path):
    # a run of a minute or more even on an idle machine (5e7 ticks); SIGINT after a second must stop
    # it within a fraction of a second
    code = textwrap.dedent(f"""
        import sys, time, tocsim
        w = tocsim.load_world({str(SIX)!r}, set={{"duration": 50000, "log_every": 100000}})
        print("start", flush=True)
        t0 = time.monotonic()
        try:
            tocsim.run(w, out={str(tmp_path / "run")!r}, trace=False)
        except KeyboardInterrupt:
            print("interrupted after", time.monotonic() - t0, flush=True)
            sys.exit(3)
        sys.exit(0)
    """)
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, cwd=tmp_path, env=os.environ)
    assert p.stdout.readline().strip() == "start"
    time.sleep(1.5)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    assert p.returncode == 3, (out, err)
    assert time.monotonic() - sent < 5.0
    assert leftovers(tmp_path) == [], leftovers(tmp_path)


def test_ctrl_c_inside_a_python_law_is_keyboard_interrupt_not_a_controller_stop(tmp_path):
    def law(t, q, q_r):
        if t >= 0.01:
            raise KeyboardInterrupt
        return np.zeros((6, 2))

    w = tocsim.load_world(SIX, set={"duration": 0.1})
    with pytest.raises(KeyboardInterrupt):
        tocsim.run(w, out=str(tmp_path / "run"), controller=law)
    assert leftovers(tmp_path) == []
    # any other exception of the law still propagates as itself, and writes nothing either
    def bad(t, q, q_r):
        raise ZeroDivisionError("law bug")
    with pytest.raises(ZeroDivisionError):
        tocsim.run(w, out=str(tmp_path / "run2"), controller=bad)


def test_two_threads_stepping_one_simulation_get_an_error_never_an_abort():
    # Bullet steps take long enough that the two threads overlap many times
    w = tocsim.load_world(SIX, set={"duration": 0.6, "engine": "bullet"})
    sim = tocsim.Simulation(w)
    errors, other = [], []

    def stepper():
        for _ in range(300):
            try:
                if sim.done:
                    return
                sim.step(np.zeros((6, 2)))
            except tocsim.SimulationError as e:
                (errors if "another thread" in str(e) else other).append(str(e))

    threads = [threading.Thread(target=stepper) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert other == [] or all("run is over" in e for e in other), other
    assert errors, "the two threads never overlapped: the check saw nothing"
    # the refused steps changed nothing: the run still ends at its duration
    while not sim.done:
        sim.step(np.zeros((6, 2)))
    assert sim.summary()["duration"] == pytest.approx(0.6)
