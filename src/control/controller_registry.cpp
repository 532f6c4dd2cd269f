#include <algorithm>

#include "control/controller.h"
#include "control/laws.h"
#include "core/check.h"

namespace tocsim::control {

std::vector<std::string> BuiltinLaws() { return {"consensus", "timeopt", "timeopt-local"}; }

core::Result<std::unique_ptr<Controller>> MakeBuiltinController(const std::string& law,
                                                                const ControlSetup& setup) {
  TOCSIM_CHECK(setup.graph != nullptr);
  if (law == "consensus") return MakeConsensus(setup);
  if (law == "timeopt") return MakeTimeOpt(setup);
  if (law == "timeopt-local") return MakeTimeOptLocal(setup);
  return core::BadInput("", 0, "controller.law",
                        "unknown law '" + law + "'; built-in laws: consensus, timeopt, "
                        "timeopt-local (or controller: {plugin: path/to/lib.so})");
}

double NoOvershootGain(const model::Graph& graph, double dt_s) {
  return 1.0 / (dt_s * graph.max_H_diag());
}

}  // namespace tocsim::control
