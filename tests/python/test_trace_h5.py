"""trace.h5 (`output.trace: hdf5`) read with h5py and nothing of tocsim's, against trace.csv read
with numpy alone: the same float64 numbers, bit for bit; and tocsim.read_run reads either."""
import h5py
import numpy as np

import tocsim
from conftest import SOURCE_DIR, tocsim_run, write_world

NOISE = "noise: {seed: 3, speed_std: 0.01, torque_std: 0.001}"


def _run_both(tmp_path, engine="ideal"):
    for name, extra in (("csv", ""), ("h5", "\noutput: {trace: hdf5}")):
        world = write_world(tmp_path / f"{name}.yaml",
                            {"duration:": "duration: 0.4",
                             "graph:": f"graph: {{topology: complete, pinned: [0]}}\n"
                                       f"engine: {engine}\nlog_every: 7\n{NOISE}{extra}"})
        done = tocsim_run("run", world, "--out", tmp_path / name, "-q")
        assert done.returncode == 0, done.stderr
    return tmp_path / "csv", tmp_path / "h5"


def _csv_columns(path):
    """trace.csv by numpy alone: {name: (samples, robots) float64}, t as (samples,)."""
    with open(path) as f:
        names = f.readline().strip().split(",")
    table = np.loadtxt(path, delimiter=",", skiprows=1, dtype=np.float64)
    robot = table[:, names.index("robot")]
    n = int(robot.max()) + 1
    return {name: table[:, k].reshape(-1, n) for k, name in enumerate(names)}, names, n


def _same_bits(a, b):
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))


def test_h5py_reads_the_same_numbers_as_the_csv(tmp_path):
    csv_dir, h5_dir = _run_both(tmp_path)
    columns, names, n = _csv_columns(csv_dir / "trace.csv")
    with h5py.File(h5_dir / "trace.h5", "r") as f:
        assert f.attrs["columns"] == ",".join(names)
        assert f.attrs["robots"] == n == 6
        assert f.attrs["engine"] == "ideal" and f.attrs["seed"] == 3
        assert f.attrs["name"] == "six-robots" and f.attrs["law"] == "timeopt"
        assert f.attrs["dt"] == 0.001 and f.attrs["log_every"] == 7
        assert f["robot"][()].tolist() == list(range(n))
        t = f["t"][()]
        assert _same_bits(t, columns["t"][:, 0])
        assert f["wR"].attrs["unit"] == "rad/s" and f["tauL"].attrs["unit"] == "N m"
        for name in names:
            if name in ("t", "robot"):
                continue
            data = f[name]
            assert data.dtype == np.float64 and data.shape == (len(t), n), name
            assert data.compression == "gzip" and data.shuffle and data.chunks is not None
            assert _same_bits(data[()], columns[name]), name
        # every trace column has its dataset, and nothing else is there
        assert sorted(f.keys()) == sorted(names)


def test_read_run_reads_an_hdf5_run_as_it_reads_the_csv_one(tmp_path):
    csv_dir, h5_dir = _run_both(tmp_path, engine="bullet")
    a, b = tocsim.read_run(csv_dir), tocsim.read_run(h5_dir)
    assert a.summary == b.summary
    assert sorted(a.trace) == sorted(b.trace)
    assert "slipR" in b.trace
    for name, column in a.trace.items():
        assert _same_bits(b.trace[name], column), name


def test_pandas_can_frame_a_column_from_h5py(tmp_path):
    pd = __import__("pytest").importorskip("pandas")
    _, h5_dir = _run_both(tmp_path)
    with h5py.File(h5_dir / "trace.h5", "r") as f:
        frame = pd.DataFrame(f["v"][()], index=f["t"][()], columns=f["robot"][()])
    assert frame.shape[1] == 6 and frame.index[0] == 0.0



def test_a_plugin_worlds_law_attribute_says_plugin(tmp_path):
    # a world whose law is a plugin names no built-in law: the attribute says plugin, as the
    # API's World.law does
    world = SOURCE_DIR / "worlds" / "plugin_example.yaml"
    done = tocsim_run("run", world, "--out", tmp_path / "run", "-q", "--duration", "0.05",
                      "--set", "output.trace=hdf5")
    assert done.returncode == 0, done.stderr
    with h5py.File(tmp_path / "run" / "trace.h5", "r") as f:
        assert f.attrs["law"] == "plugin"
    assert tocsim.load_world(world).law == "plugin"
