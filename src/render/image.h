#pragma once
/// \file An RGB image in memory, rows from the top.

#include <cstdint>
#include <vector>

namespace tocsim::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3 bytes, row 0 at the top

  /// The three bytes of pixel (x, y), x to the right and y down from the top-left corner.
  const std::uint8_t* at(int x, int y) const {
    return rgb.data() + (static_cast<std::size_t>(y) * width + x) * 3;
  }
};

}  // namespace tocsim::render
