#pragma once
/// \file `controller: {plugin: ..., isolate: true}`: the plugin runs in a child process, so a
/// crash, an abort or a hang in it stops the run cleanly (exit 1 naming the plugin and the tick)
/// instead of taking tocsim down.

#include <memory>
#include <string>

#include "control/controller.h"
#include "core/diagnostic.h"

namespace tocsim::control {

/// Forks a child that loads the plugin with LoadPluginController (same search, same checks, same
/// diagnostics) and computes every tick on request; the child inherits the setup, formation
/// included. The tick's wheel speeds, poses, the formation's per-robot references and leader,
/// and the torques and alphas travel through shared memory, and so do the messages of a plugin
/// that sends them (each tick's inbox to the child, its outbox back; the host delivers them as for
/// an in-process plugin); one byte each way over a pipe says "go" and "done". A tick that takes
/// longer than `deadline_s` (s) kills the child. The child dies with tocsim (PDEATHSIG) and ignores
/// SIGINT / SIGTERM, which tocsim itself handles. Failures come back as failure().
core::Result<std::unique_ptr<Controller>> LoadIsolatedPluginController(
    const std::string& path_or_name, const std::string& world_dir, const ControlSetup& setup,
    double deadline_s);

}  // namespace tocsim::control
