#pragma once
/// \file Small text helpers for diagnostics.

#include <string>
#include <vector>

namespace tocsim::core {

/// ` (did you mean 'topology'?)` when one of `options` is within two edits of `word`, else "".
std::string DidYouMean(const std::string& word, const std::vector<std::string>& options);

/// The one wording of a name that is not among a table's: "unknown <one> 'name'; <many>: a, b, c
/// (did you mean 'x'?)<note>", e.g. "unknown engine 'ode'; engines: ideal, bullet".
std::string UnknownName(const std::string& one, const std::string& name, const std::string& many,
                        const std::vector<std::string>& names, const std::string& note = "");

}  // namespace tocsim::core
