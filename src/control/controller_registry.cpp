#include <algorithm>

#include "control/controller.h"
#include "control/laws.h"
#include "core/check.h"
#include "core/text.h"
#include "model/law.h"

namespace tocsim::control {

std::vector<std::string> BuiltinLaws() { return model::Names(model::kLaws); }

core::Result<std::unique_ptr<Controller>> MakeBuiltinController(const std::string& law,
                                                                const ControlSetup& setup) {
  TOCSIM_CHECK(setup.graph != nullptr);
  const std::optional<model::Law> id = model::FindLaw(law);
  if (!id) {
    return core::BadInput("", 0, "controller.law",
                          "unknown law '" + law + "'" + core::DidYouMean(law, BuiltinLaws()) +
                              "; built-in laws: " + model::JoinNames(model::kLaws, ", ") +
                              " (or controller: {plugin: path/to/lib.so})");
  }
  switch (*id) {
    case model::Law::kConsensus:
      return MakeConsensus(setup);
    case model::Law::kTimeOpt:
      return MakeTimeOpt(setup);
    case model::Law::kTimeOptLocal:
      return MakeTimeOptLocal(setup);
    case model::Law::kRelay:
      return MakeRelay(setup);
  }
  TOCSIM_CHECK(false);
  return MakeTimeOpt(setup);
}

void DeliverMessages(const model::Graph& graph, int size, std::span<const double> outbox,
                     std::span<double> inbox) {
  TOCSIM_CHECK(outbox.size() == static_cast<std::size_t>(graph.size() * size));
  TOCSIM_CHECK(inbox.size() == static_cast<std::size_t>(graph.edge_count() * size));
  // slot e of the CSR holds what robot in_idx[e] sent
  const std::vector<int>& from = graph.in_idx();
  for (std::size_t e = 0; e < from.size(); ++e) {
    const auto src = outbox.subspan(static_cast<std::size_t>(from[e] * size), size);
    std::copy(src.begin(), src.end(), inbox.begin() + static_cast<std::ptrdiff_t>(e * size));
  }
}

double NoOvershootGain(const model::Graph& graph, double dt_s) {
  return 1.0 / (dt_s * graph.max_H_diag());
}

}  // namespace tocsim::control
