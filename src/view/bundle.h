#pragma once
/// \file Private to src/view: the viewer's JavaScript (src/view/web, bundled by esbuild when
/// tocsim is built), embedded in the binary.

#include <string_view>

namespace tocsim::view {

/// The bundle, one script; empty when the build had no node and npm.
std::string_view Bundle();

}  // namespace tocsim::view
