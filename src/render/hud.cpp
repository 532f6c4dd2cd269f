#include "render/hud.h"

#include <vector>

#include <stb/stb_easy_font.h>

namespace tocsim::render {

float AppendText(const std::string& text, float x_px, float y_px, float scale, const float rgba[4],
                 std::vector<float>* out) {
  // stb_easy_font writes 4 vertices of 16 bytes (x, y, z floats and 4 colour bytes) per quad
  struct Vertex {
    float x, y, z;
    unsigned char c[4];
  };
  std::vector<Vertex> quads(text.size() * 64 + 64);
  std::string copy = text;
  const int n = stb_easy_font_print(0.0f, 0.0f, copy.data(), nullptr, quads.data(),
                                    static_cast<int>(quads.size() * sizeof(Vertex)));
  for (int q = 0; q < n; ++q) {
    const Vertex* v = &quads[4 * q];
    for (int k : {0, 1, 2, 0, 2, 3}) {
      out->insert(out->end(), {x_px + scale * v[k].x, y_px + scale * v[k].y, 0.0f, rgba[0], rgba[1],
                               rgba[2], rgba[3]});
    }
  }
  return scale * static_cast<float>(stb_easy_font_width(copy.data()));
}

float TextLineHeight(float scale) { return 12.0f * scale; }

}  // namespace tocsim::render
