#include "control/law_table.h"

#include <algorithm>
#include <iterator>
#include <limits>
#include <optional>

#include "control/controller.h"
#include "core/check.h"
#include "core/text.h"
#include "model/law.h"

namespace tocsim::control {

std::vector<std::string> BuiltinLaws() { return model::Names(model::kLaws); }

// the laws' factories, each in its own file
std::unique_ptr<Controller> MakeConsensus(const ControlSetup& setup);
std::unique_ptr<Controller> MakeTimeOpt(const ControlSetup& setup);
std::unique_ptr<Controller> MakeTimeOptLocal(const ControlSetup& setup);
std::unique_ptr<Controller> MakeRelay(const ControlSetup& setup);

namespace {

// in model::kLaws's order
constexpr LawRow kLawRows[] = {
    {model::Law::kConsensus, &MakeConsensus, true, InnerRate::kGain},
    {model::Law::kTimeOpt, &MakeTimeOpt, false, InnerRate::kGainTimesAlphaMax},
    {model::Law::kTimeOptLocal, &MakeTimeOptLocal, false, InnerRate::kGainTimesAlphaMax},
    {model::Law::kRelay, &MakeRelay, false, InnerRate::kDeadbeat},
};
static_assert(std::size(kLawRows) == model::kLaws.size(), "a row for every law of model/law.h");

}  // namespace

const LawRow* FindLawRow(std::string_view name) {
  const std::optional<model::Law> id = model::FindLaw(name);
  if (!id) return nullptr;
  for (const LawRow& row : kLawRows) {
    if (row.id == *id) return &row;
  }
  TOCSIM_CHECK(false && "a law of model/law.h without a row");
  return nullptr;
}

core::Result<std::unique_ptr<Controller>> MakeBuiltinController(const std::string& law,
                                                                const ControlSetup& setup) {
  TOCSIM_CHECK(setup.graph != nullptr);
  const LawRow* row = FindLawRow(law);
  if (row == nullptr) {
    return core::BadInput("", 0, "controller.law",
                          core::UnknownName("law", law, "built-in laws", BuiltinLaws(),
                                            std::string(model::kPluginHint)));
  }
  return row->make(setup);
}

ResolvedGains ResolveGains(const model::World& world) {
  const model::ControllerSpec& c = world.spec.controller;
  ResolvedGains g;
  g.gain = c.gain_auto ? NoOvershootGain(world.graph, world.spec.dt_s) : c.gain;
  switch (c.alpha_max_mode) {
    case model::ControllerSpec::AlphaMax::kAuto:
      // alpha_max = 1 / (dt k max_i H_ii): I - dt alpha k H has no overshoot (ALGORITHM.md 4)
      g.alpha_max = NoOvershootGain(world.graph, world.spec.dt_s) / g.gain;
      break;
    case model::ControllerSpec::AlphaMax::kValue:
      g.alpha_max = c.alpha_max_value;
      break;
    case model::ControllerSpec::AlphaMax::kInf:
      g.alpha_max = std::numeric_limits<double>::infinity();
      break;
  }
  if (const LawRow* row = FindLawRow(c.law); row && row->alpha_fixed) g.alpha_max = 1.0;
  return g;
}

double InnerRateOf(const model::World& world, const ResolvedGains& g) {
  const double per_tick = 1.0 / world.spec.dt_s;
  const LawRow* row = FindLawRow(world.spec.controller.law);
  switch (row ? row->inner_rate : InnerRate::kDeadbeat) {
    case InnerRate::kGain:
      return std::min(g.gain, per_tick);
    case InnerRate::kGainTimesAlphaMax:
      return std::min(g.gain * g.alpha_max, per_tick);
    case InnerRate::kDeadbeat:
      break;
  }
  return per_tick;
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
