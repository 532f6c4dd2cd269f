#pragma once
/// \file The command line's progress lines and warnings: those of src/run (run/progress.h).

#include "run/progress.h"

namespace tocsim::app {

using run::PrintWarnings;
using run::Progress;

}  // namespace tocsim::app
