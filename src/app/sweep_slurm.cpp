// The Slurm backend of `tocsim sweep` (issue 7 section 4): submits the pending runs as a job array
// of `tocsim sweep DIR --task I` (slurm_backend.h) and waits for it.
#include "app/sweep.h"

namespace tocsim::app {

core::Status RunSlurm(const SweepLaunch& /*launch*/) {
  return core::BadInput("", 0, "--backend",
                        "slurm is not built yet; use --backend local (the default)");
}

}  // namespace tocsim::app
