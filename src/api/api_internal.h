#pragma once
/// \file What the public API's classes hold (private to src/api).

#include "core/diagnostic.h"
#include "model/world_spec.h"
#include "tocsim/tocsim.h"

namespace tocsim {

struct World::Impl {
  model::World world;
};

}  // namespace tocsim

namespace tocsim::api {

/// The public error for a diagnostic (what() is the command line's line).
Error ToError(const core::Diagnostic& d);

/// A copy of the world with a built-in law and an engine swapped in (empty: unchanged).
model::World WithLawAndEngine(const model::World& world, const std::string& law,
                              const std::string& engine);

}  // namespace tocsim::api
