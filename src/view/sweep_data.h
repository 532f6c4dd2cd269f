#pragma once
/// \file Private to src/view: a sweep folder as its page reads it (sweep.md's table of points,
/// sweep.csv's runs, the t_c plots, each run's page).

#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/diagnostic.h"

namespace tocsim::view {

/// The sweep page's data for folder `dir`, whose page will be `out` (links to the runs' pages are
/// relative to it). Bad input naming the file on a missing or malformed sweep.csv or sweep.md.
core::Result<nlohmann::json> SweepJson(const std::filesystem::path& dir,
                                       const std::filesystem::path& out);

}  // namespace tocsim::view
