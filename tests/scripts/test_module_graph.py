"""scripts/module-graph.py on small trees written here, and on the repository itself."""
import os
import pathlib
import subprocess
import sys

SOURCE = pathlib.Path(os.environ.get("TOCSIM_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
SCRIPT = SOURCE / "scripts" / "module-graph.py"


def check(root):
    return subprocess.run([sys.executable, str(SCRIPT), str(root)], capture_output=True,
                          text=True)


def tree(tmp_path, files):
    for name, text in files.items():
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return tmp_path


def test_the_repository_has_no_climbing_dependency():
    r = check(SOURCE)
    assert r.returncode == 0, r.stderr


def test_an_include_downwards_passes(tmp_path):
    root = tree(tmp_path, {"src/sim/a.cpp": '#include "engine/engine.h"\n#include "core/x.h"\n',
                           "src/core/x.h": "#pragma once\n"})
    assert check(root).returncode == 0


def test_an_include_that_climbs_fails_naming_file_and_line(tmp_path):
    root = tree(tmp_path, {"src/api/a.cpp": '// x\n#include "run/run_world.h"\n'
                                            '#include "app/run_pipeline.h"\n'})
    r = check(root)
    assert r.returncode == 1
    assert "src/api/a.cpp:3: error: src/api includes app/" in r.stderr


def test_a_sibling_include_fails(tmp_path):
    r = check(tree(tmp_path, {"src/engine/e.cpp": '#include "control/controller.h"\n'}))
    assert r.returncode == 1 and "src/engine includes control/" in r.stderr


def test_a_link_that_climbs_fails(tmp_path):
    r = check(tree(tmp_path, {"src/api/CMakeLists.txt":
                              "add_library(tocsim_api a.cpp)\n"
                              "target_link_libraries(tocsim_api PRIVATE tocsim_run\n"
                              "  tocsim_app_lib Threads::Threads)\n"}))
    assert r.returncode == 1 and "src/api/CMakeLists.txt:2: error: src/api links tocsim_app" \
        in r.stderr


def test_the_python_module_sees_only_the_public_headers(tmp_path):
    r = check(tree(tmp_path, {"src/core/x.h": "", "python/m.cpp":
                              '#include "tocsim/tocsim.h"\n#include "sim/simulation.h"\n'}))
    assert r.returncode == 1 and "python/m.cpp:2" in r.stderr


def test_an_undeclared_module_fails(tmp_path):
    r = check(tree(tmp_path, {"src/newthing/a.cpp": "\n"}))
    assert r.returncode == 1 and "src/newthing: error: the module is not in the graph" in r.stderr
