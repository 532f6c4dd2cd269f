#pragma once
/// \file Small text helpers for diagnostics.

#include <string>
#include <vector>

namespace tocsim::core {

/// ` (did you mean 'topology'?)` when one of `options` is within two edits of `word`, else "".
std::string DidYouMean(const std::string& word, const std::vector<std::string>& options);

}  // namespace tocsim::core
