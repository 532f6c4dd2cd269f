# SPDX-License-Identifier: Apache-2.0
"""Frames as numpy arrays, drawn off-screen by the renderer of `tocsim render` (OSMesa, no GPU or
display needed): of a Simulation as it runs, or of a finished run at a fixed frame rate. The
render stack is loaded on the first Renderer, not on `import tocsim`."""
import numpy as np

CAMERAS = ("follow", "top", "chase")


def _module():
    from . import _render  # the OSMesa-backed module, loaded only when something renders
    return _render


class Renderer:
    """Draws a world's team, with the look of `tocsim render` (ground grid, URDF visuals in their
    colours, each robot's identity marker, graph edges, the pinned robots' rings, the HUD).

    world: a World (load_world, parse_world). width, height: pixels. camera: "follow", "top" or
    "chase" (as `tocsim render --camera`). msaa: multisample count (0 turns it off).
    """

    def __init__(self, world, width=640, height=360, camera="follow", msaa=4):
        if camera not in CAMERAS:
            raise ValueError(f"camera {camera!r} is not one of {CAMERAS}")
        if int(width) < 16 or int(height) < 16:
            raise ValueError(f"frame size {width}x{height}: at least 16x16 pixels")
        self.world = world
        self._r = _module().FrameRenderer(world.source_text, world.file, int(width), int(height),
                                          camera, int(msaa))
        self._wheels = np.zeros((world.n_robots, 2))
        self._last = None  # (t, wheel speeds) of the previous frame of a Simulation

    def frame(self, poses, wheel_angles=None, t=0.0, max_abs_tau=0.0, converged=False):
        """One frame, (height, width, 3) uint8 RGB, row 0 at the top. poses: (n, 3) [x, y, yaw]
        or (n, 6) [x, y, yaw, z, roll, pitch]; wheel_angles: (n, 2) [right, left] joint angles
        (rad, default 0); t, max_abs_tau, converged: shown in the HUD."""
        wheels = np.zeros((self.world.n_robots, 2)) if wheel_angles is None else wheel_angles
        return self._r.render(np.asarray(poses, dtype=np.float64),
                              np.asarray(wheels, dtype=np.float64), float(t), float(max_abs_tau),
                              bool(converged))

    def simulation_frame(self, sim, max_abs_tau=0.0, converged=False):
        """The frame of a Simulation now. Its wheels turn by the wheel speeds integrated between
        the calls (the picture's wheel angles; the run itself does not track them)."""
        q = np.array(sim.wheel_speeds, dtype=np.float64)
        if self._last is not None and sim.t >= self._last[0]:
            self._wheels += 0.5 * (q + self._last[1]) * (sim.t - self._last[0])
        self._last = (sim.t, q)
        poses = np.array(sim.poses, dtype=np.float64)[:, :3]
        return self.frame(poses, self._wheels, sim.t, max_abs_tau, converged)

    def restart(self):
        """Forgets the wheel angles integrated so far (a new episode)."""
        self._wheels[:] = 0.0
        self._last = None


def render(world, run, fps=30.0, width=640, height=360, camera="follow", msaa=4, speed=1.0):
    """The frames of a finished run (a Run from run() or read_run()) of `world`, one every
    speed / fps simulated seconds from t = 0 to the run's end, poses interpolated between logged
    samples and wheels turned by the integrated wheel speeds: (frames, height, width, 3) uint8."""
    if not fps > 0 or not speed > 0:
        raise ValueError(f"fps {fps} and speed {speed} must be positive")
    T = run.trace
    t = np.asarray(T["t"], dtype=np.float64)
    t = t[:, 0] if t.ndim == 2 else t
    if t.size < 1:
        raise ValueError("render: the run has no samples")
    cols = ["x", "y", "yaw"] + (["z", "roll", "pitch"] if all(c in T for c in ("z", "roll", "pitch"))
                                else [])
    data = {c: np.asarray(T[c], dtype=np.float64) for c in cols}
    data["yaw"] = np.unwrap(data["yaw"], axis=0)
    # wheel joint angles: the wheel speeds integrated by the trapezoid rule over the samples
    wheels = []
    for c in ("wR", "wL"):
        w = np.asarray(T[c], dtype=np.float64)
        steps = 0.5 * (w[1:] + w[:-1]) * np.diff(t)[:, None]
        wheels.append(np.vstack([np.zeros((1, w.shape[1])), np.cumsum(steps, axis=0)]))
    tau = np.maximum(np.abs(np.asarray(T.get("tauR", np.zeros_like(data["x"])))),
                     np.abs(np.asarray(T.get("tauL", np.zeros_like(data["x"]))))).max(axis=1)
    r = Renderer(world, width, height, camera, msaa)
    interval = speed / fps
    count = int(np.floor(t[-1] / interval + 1e-9)) + 1
    frames = np.empty((count, int(height), int(width), 3), dtype=np.uint8)
    for k in range(count):
        tk = min(k * interval, t[-1])
        j = int(np.clip(np.searchsorted(t, tk, side="right") - 1, 0, max(0, t.size - 2)))
        u = 0.0 if t.size < 2 or t[j + 1] == t[j] else (tk - t[j]) / (t[j + 1] - t[j])
        u = min(max(u, 0.0), 1.0)
        jn = min(j + 1, t.size - 1)

        def at(a):
            return (1 - u) * a[j] + u * a[jn]

        poses = np.stack([at(data[c]) for c in cols], axis=1)
        angles = np.stack([at(wheels[0]), at(wheels[1])], axis=1)
        frames[k] = r.frame(poses, angles, tk, tau[j])
    return frames


def render_run(path, fps=30.0, width=640, height=360, camera="follow", msaa=4, speed=1.0):
    """render() of the run folder at `path` (its world.yaml and trace), as `tocsim render` would
    draw it, to numpy frames."""
    import pathlib

    from . import load_world, read_run
    folder = pathlib.Path(path)
    return render(load_world(folder / "world.yaml"), read_run(folder), fps, width, height, camera,
                  msaa, speed)
