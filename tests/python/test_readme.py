"""The README's "From Python" example and examples/python/ run as they stand."""
import os
import re
import subprocess
import sys

from conftest import SOURCE_DIR


def linked_checkout(tmp_path):
    """A folder that looks like the repository (worlds/, models/) but writes into tmp_path."""
    for name in ("worlds", "models"):
        os.symlink(SOURCE_DIR / name, tmp_path / name)
    return tmp_path


def test_the_from_python_section_runs(tmp_path, monkeypatch):
    readme = (SOURCE_DIR / "README.md").read_text()
    section = readme.split("## From Python", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert blocks, "README has no python block under 'From Python'"
    monkeypatch.chdir(linked_checkout(tmp_path))
    for code in blocks:
        exec(compile(code, "README.md", "exec"), {})
    assert (tmp_path / "runs" / "ring" / "trace.csv").exists()


def test_the_sweep_example_draws_t_c_against_tau_max(tmp_path):
    out = subprocess.run(
        [sys.executable, str(SOURCE_DIR / "examples" / "python" / "sweep_tau_max.py"),
         "--world", str(SOURCE_DIR / "worlds" / "six_robots.yaml"), "--duration", "0.6",
         "--tau-max", "0.02", "0.05", "0.1", "--out", str(tmp_path / "tc.png")],
        capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    rows = [line.split(",") for line in out.stdout.split()[1:]]
    taus, tcs, bounds = ([float(r[k]) for r in rows] for k in range(3))
    # T* = max_i ||C (q_r - q_i(0))||_inf / tau_max: T* tau_max is the same for every tau_max
    products = [t * b for t, b in zip(taus, bounds)]
    assert max(products) - min(products) <= 1e-12 * max(products)
    # more torque, faster; never faster than the bound
    assert tcs == sorted(tcs, reverse=True)
    assert all(tc >= b for tc, b in zip(tcs, bounds))
    assert (tmp_path / "tc.png").read_bytes()[:4] == b"\x89PNG"
