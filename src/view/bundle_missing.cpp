// The bundle of a tocsim built without node and npm: none (`tocsim view` says how to get it).
#include "view/bundle.h"

namespace tocsim::view {

std::string_view Bundle() { return {}; }

}  // namespace tocsim::view
