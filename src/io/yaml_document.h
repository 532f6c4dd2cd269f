#pragma once
/// \file YAML text to one checked document (yaml-cpp); private to src/io.

#include <string>

#include <yaml-cpp/yaml.h>

#include "core/diagnostic.h"

namespace tocsim::io {

/// Parses `text` as exactly one YAML document: syntax errors, a second document (`---`),
/// collections nested deeper than kMaxNestingDepth and aliases that expand to more nodes than the
/// text could hold become `file:line: error: ...` diagnostics. The text must already be valid
/// UTF-8.
core::Result<YAML::Node> LoadSingleYamlDocument(const std::string& text, const std::string& file);

}  // namespace tocsim::io
