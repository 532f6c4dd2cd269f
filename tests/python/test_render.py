"""tocsim.Renderer, render_run and the environments' rgb_array mode: frames as numpy arrays from
the renderer of `tocsim render`, checked against that command's own PNG frames and the identity
colours of src/render/scene.cpp."""
import os
import subprocess
import sys

import numpy as np
import pytest

import tocsim
from conftest import SIX, tocsim_run

# RobotColor (src/render/scene.cpp): tab10, cycled
TAB10 = np.array([[0.89, 0.10, 0.11], [1.00, 0.50, 0.00], [0.17, 0.63, 0.17], [0.58, 0.40, 0.74],
                  [0.09, 0.75, 0.81], [0.97, 0.51, 0.75]]) * 255


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("render") / "run"
    done = tocsim_run("run", SIX, "--duration", "0.2", "-q", "--out", out)
    assert done.returncode == 0, done.stderr
    return out


def png_rgb(path):
    raw = subprocess.run(["ffmpeg", "-loglevel", "error", "-i", str(path), "-f", "rawvideo",
                          "-pix_fmt", "rgb24", "-"], capture_output=True, check=True).stdout
    return np.frombuffer(raw, np.uint8)


def test_frames_of_a_run_folder_are_those_of_tocsim_render(run_dir, tmp_path):
    frames = tocsim.render_run(run_dir, fps=10, width=320, height=180)
    assert frames.shape == (3, 180, 320, 3) and frames.dtype == np.uint8  # t = 0, 0.1, 0.2
    cli = tmp_path / "frames"
    done = tocsim_run("render", run_dir, "--frames", cli, "--fps", "10", "--width", "320",
                      "--height", "180", "-q")
    assert done.returncode == 0, done.stderr
    names = sorted(os.listdir(cli))
    assert len(names) == len(frames)
    for k, name in enumerate(names):
        a = png_rgb(cli / name).reshape(180, 320, 3)
        differ = np.abs(a.astype(int) - frames[k].astype(int)).max(axis=2) > 0
        # the same scene bit for bit; only the HUD's text (the command shows alpha from the
        # trace) may differ, and it sits in the top-left corner
        ys, xs = np.nonzero(differ)
        assert np.all(xs < 160) and np.all(ys < 60), (k, xs.max(initial=0), ys.max(initial=0))
        assert differ.sum() < 0.01 * differ.size


def colour_pixels(frame, rgb, tol=10):
    return int((np.abs(frame.astype(int) - rgb[None, None, :]).max(axis=2) <= tol).sum())


def test_every_robots_identity_colour_is_drawn_and_a_moved_robot_changes_the_frame():
    world = tocsim.load_world(SIX)
    r = tocsim.Renderer(world, width=480, height=270, camera="top")
    poses = np.array([[0.6 * (i % 3), 0.6 * (i // 3), 0.3 * i] for i in range(6)])
    frame = r.frame(poses)
    assert frame.shape == (270, 480, 3) and frame.dtype == np.uint8
    for i in range(6):
        assert colour_pixels(frame, TAB10[i]) >= 5, f"robot {i}'s marker colour is missing"
    np.testing.assert_array_equal(r.frame(poses), frame)  # same state, same bytes
    moved = poses.copy()
    moved[3, 0] += 0.2
    assert not np.array_equal(r.frame(moved), frame)


def test_bad_arguments_are_value_errors():
    world = tocsim.load_world(SIX)
    with pytest.raises(ValueError, match="camera"):
        tocsim.Renderer(world, camera="fisheye")
    r = tocsim.Renderer(world, width=64, height=36)
    with pytest.raises(ValueError, match="poses"):
        r.frame(np.zeros((5, 3)))
    with pytest.raises(ValueError, match="wheel"):
        r.frame(np.zeros((6, 3)), np.zeros((6, 3)))


def test_consensus_env_renders_rgb_array_frames():
    env = tocsim.ConsensusEnv(SIX, set={"duration": 0.05}, render_mode="rgb_array", width=320,
                              height=180)
    assert "rgb_array" in env.metadata["render_modes"] and env.metadata["render_fps"] > 0
    with pytest.raises(RuntimeError, match="reset"):
        env.render()
    env.reset(seed=0)
    first = env.render()
    assert first.shape == (180, 320, 3) and first.dtype == np.uint8
    for _ in range(30):
        env.step(np.full((6, 2), env.world.tau_max))
    assert not np.array_equal(env.render(), first)  # the team moved
    p = tocsim.ConsensusParallelEnv(SIX, set={"duration": 0.05}, render_mode="rgb_array",
                                    width=160, height=90)
    p.reset(seed=0)
    assert p.render().shape == (90, 160, 3)
    assert tocsim.ConsensusEnv(SIX).render() is None  # no render mode: None, as Gymnasium says


def test_import_tocsim_does_not_load_the_render_stack():
    code = ("import sys, tocsim; "
            "maps = open('/proc/self/maps').read(); "
            "print('_render' in sys.modules, 'OSMesa' in maps, 'LLVM' in maps)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=os.environ)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["False", "False", "False"]
