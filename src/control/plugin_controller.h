#pragma once
/// \file A control law from a shared library through the C ABI of tocsim_plugin.h, wrapped as a
/// Controller.

#include <memory>
#include <string>
#include <vector>

#include "control/controller.h"
#include "core/diagnostic.h"

namespace tocsim::control {

/// Where a plugin named in a world is looked for, in order. A value with a '/' is a path (the world
/// reader has already resolved it against the world file) and is the only candidate. A bare name
/// such as `timeopt_local_c` is looked for in `world_dir` as `NAME` and `libNAME.so`, then as
/// `libNAME.so` in each folder of $TOCSIM_PLUGIN_PATH (colon-separated), in the installed plugin
/// folder (InstalledPluginDir) and in the build's plugin folder (where examples/plugins land).
std::vector<std::string> PluginCandidates(const std::string& path_or_name,
                                          const std::string& world_dir);

/// Loads the plugin (the first of PluginCandidates that exists), checks its ABI version and its
/// five symbols, and creates its controller for `setup`. A bad-input diagnostic with key
/// `controller.plugin` naming the library and what is wrong when the file is missing, is not a
/// shared library, lacks a symbol, was built for another ABI version, or refuses the setup; the
/// caller puts the world file and line on it. The library stays loaded while the controller lives.
/// A non-zero status from the plugin's compute is reported through Controller::failure().
core::Result<std::unique_ptr<Controller>> LoadPluginController(const std::string& path_or_name,
                                                               const std::string& world_dir,
                                                               const ControlSetup& setup);

/// In-process plugins: a fault (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT) inside the plugin's
/// compute jumps back out of it and fails the tick through Controller::failure(): `the plugin
/// 'NAME' (PATH) crashed in tocsim_plugin_compute at tick K (t = ... s) (signal 11, Segmentation
/// fault)`; the plugin is not called again. A fault in its name or create prints the same and
/// exits 1. The isolated plugin's child calls this first, so that its parent sees the signal
/// itself.
void KeepDefaultFaultSignals();

/// The folder where the build puts example plugins (a compile-time path into the build tree).
std::string BuiltPluginDir();

/// LIBDIR/tocsim/plugins under the prefix the running code is installed in, found from the file
/// this code was loaded from (the tocsim program in PREFIX/BINDIR or libtocsim in PREFIX/LIBDIR),
/// so a moved install still finds its plugins; empty when the code runs from elsewhere (a build
/// tree).
std::string InstalledPluginDir();

}  // namespace tocsim::control
