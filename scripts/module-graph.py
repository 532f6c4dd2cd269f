#!/usr/bin/env python3
"""Checks that dependencies between the modules of src/ run one way, and exits 1 on any that
climbs: an `#include "X/..."` in src/M, or a `target_link_libraries` of a tocsim_X target in
src/M/CMakeLists.txt, where X is not M and not below M in the graph declared here. The Python
module (python/tocsim_module.cpp) may include only the public headers (include/tocsim/); its
render module (python/render_module.cpp, tocsim._render) the renderer and the readers below it.

The graph, each module with the modules it may use directly (and, through them, everything
below them):

    app     -> run, plot, render, view      (the command line; the only code that sees all)
    view    -> run, render, io              (the interactive viewer)
    api     -> run                          (libtocsim: no CLI11, no renderer, no gnuplot)
    run     -> factory, io                  (one run into its folder)
    factory -> sim, engine, control
    plot    -> io                           (gnuplot)
    render  -> model                        (OSMesa / GL)
    sim     -> engine, control              (the tick loop)
    io      -> model                        (files: YAML, URDF, CSV, JSON)
    engine  -> model
    control -> model
    model   -> core
    core

A module missing from the table is an error: a new module says where it sits. Usage:
  scripts/module-graph.py [ROOT]      (default: the repository this script is in)
"""
import os
import re
import sys

GRAPH = {
    "app": ["run", "plot", "render", "view"],
    "view": ["run", "render", "io"],
    "api": ["run"],
    "run": ["factory", "io"],
    "factory": ["sim", "engine", "control"],
    "plot": ["io"],
    "render": ["model"],
    "sim": ["engine", "control"],
    "io": ["model"],
    "engine": ["model"],
    "control": ["model"],
    "model": ["core"],
    "core": [],
}
# the public API's headers (include/tocsim/): the api module implements them
PUBLIC = "tocsim"

INCLUDE = re.compile(r'^\s*#\s*include\s+"([A-Za-z0-9_]+)/[^"]+"', re.M)
LINK = re.compile(r"target_link_libraries\s*\(\s*(\S+)([^)]*)\)", re.S)
TARGET = re.compile(r"\btocsim_([a-z]+)")


def below(module):
    """Every module `module` may use: itself and the closure of its table entries."""
    seen, todo = {module}, list(GRAPH.get(module, []))
    while todo:
        m = todo.pop()
        if m not in seen:
            seen.add(m)
            todo.extend(GRAPH.get(m, []))
    return seen


def check_includes(root, module, allowed, problems):
    folder = os.path.join(root, "src", module)
    for dirpath, _, files in os.walk(folder):
        for name in sorted(files):
            if not name.endswith((".h", ".cpp")):
                continue
            path = os.path.join(dirpath, name)
            text = open(path, encoding="utf-8", errors="replace").read()
            for match in INCLUDE.finditer(text):
                target = match.group(1)
                ok = target in allowed or (target == PUBLIC and module == "api")
                if not ok and (target in GRAPH or target == PUBLIC):
                    line = text.count("\n", 0, match.start()) + 1
                    problems.append(f"{os.path.relpath(path, root)}:{line}: error: src/{module} "
                                    f"includes {target}/, which is not below it")


def check_links(root, module, allowed, problems):
    path = os.path.join(root, "src", module, "CMakeLists.txt")
    if not os.path.exists(path):
        return
    text = open(path, encoding="utf-8").read()
    for match in LINK.finditer(text):
        for dep in TARGET.findall(match.group(2)):
            # tocsim_engine_ideal, tocsim_control_plugin: the module is the first word
            if dep in GRAPH and dep not in allowed:
                line = text.count("\n", 0, match.start()) + 1
                problems.append(f"{os.path.relpath(path, root)}:{line}: error: src/{module} "
                                f"links tocsim_{dep}, which is not below it")


# what each Python extension module may include; any other .cpp there sees only the public API
PYTHON_MODULES = {"render_module.cpp": {"render", "io", "model", "core"}}


def check_python(root, problems):
    folder = os.path.join(root, "python")
    for name in sorted(os.listdir(folder)) if os.path.isdir(folder) else []:
        if not name.endswith(".cpp"):
            continue
        path = os.path.join(folder, name)
        text = open(path, encoding="utf-8").read()
        allowed = PYTHON_MODULES.get(name, set()) | {PUBLIC}
        for match in INCLUDE.finditer(text):
            if match.group(1) not in allowed:
                line = text.count("\n", 0, match.start()) + 1
                problems.append(f"{os.path.relpath(path, root)}:{line}: error: python/{name} "
                                f"includes {match.group(1)}/; it sees only "
                                f"{', '.join(sorted(d + '/' for d in allowed))}")


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(
        os.path.abspath(__file__)))
    problems = []
    src = os.path.join(root, "src")
    for module in sorted(os.listdir(src)):
        if not os.path.isdir(os.path.join(src, module)):
            continue
        if module not in GRAPH:
            problems.append(f"src/{module}: error: the module is not in the graph of "
                            "scripts/module-graph.py: add it with the modules it uses")
            continue
        allowed = below(module)
        check_includes(root, module, allowed, problems)
        check_links(root, module, allowed, problems)
    check_python(root, problems)
    for p in problems:
        print(p, file=sys.stderr)
    if problems:
        print(f"module-graph: {len(problems)} dependencies climb the module graph", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
