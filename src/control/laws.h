#pragma once
/// \file Factories of the built-in laws (private to the control module).

#include <memory>

#include "control/controller.h"

namespace tocsim::control {

std::unique_ptr<Controller> MakeConsensus(const ControlSetup& setup);
std::unique_ptr<Controller> MakeTimeOpt(const ControlSetup& setup);
std::unique_ptr<Controller> MakeTimeOptLocal(const ControlSetup& setup);
std::unique_ptr<Controller> MakeRelay(const ControlSetup& setup);

}  // namespace tocsim::control
