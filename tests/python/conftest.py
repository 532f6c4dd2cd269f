"""Shared fixtures: where the sources and the built program are (set by ctest)."""
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("TOCSIM_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
TOCSIM_EXE = os.environ.get("TOCSIM_EXE", str(SOURCE_DIR / "build" / "tocsim"))
SIX = SOURCE_DIR / "worlds" / "six_robots.yaml"


def write_world(path, text_changes=None):
    """Copies six_robots.yaml to `path` with the robot path made absolute and `text_changes`
    ({line prefix: new line}) applied, for runs of the real command line."""
    lines = []
    for line in SIX.read_text().splitlines():
        if line.startswith("robot:"):
            line = f"robot: {SOURCE_DIR / 'models' / 'burger' / 'burger.urdf'}"
        for prefix, new in (text_changes or {}).items():
            if line.startswith(prefix):
                line = new
        lines.append(line)
    path.write_text("\n".join(lines) + "\n")
    return path


def tocsim_run(*args):
    """Runs the built `tocsim` and returns the completed process (stdout, stderr as text)."""
    return subprocess.run([TOCSIM_EXE, *map(str, args)], capture_output=True, text=True)


@pytest.fixture
def six():
    return str(SIX)
