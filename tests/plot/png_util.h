#pragma once
// Reads a PNG's pixel size from its IHDR chunk (the first chunk, PNG specification section 11.2.2).

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <utility>

namespace tocsim::plot::testing {

/// (width, height) in pixels, or none when the file is not a PNG.
inline std::optional<std::pair<std::uint32_t, std::uint32_t>> PngSize(
    const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<unsigned char, 24> head{};
  if (!in.read(reinterpret_cast<char*>(head.data()), head.size())) return std::nullopt;
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  for (int i = 0; i < 8; ++i) {
    if (head[i] != kSignature[i]) return std::nullopt;
  }
  if (head[12] != 'I' || head[13] != 'H' || head[14] != 'D' || head[15] != 'R') return std::nullopt;
  const auto be32 = [&head](int at) {
    return (std::uint32_t{head[at]} << 24) | (std::uint32_t{head[at + 1]} << 16) |
           (std::uint32_t{head[at + 2]} << 8) | std::uint32_t{head[at + 3]};
  };
  return std::pair{be32(16), be32(20)};
}

}  // namespace tocsim::plot::testing
