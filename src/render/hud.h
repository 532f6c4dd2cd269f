#pragma once
/// \file PRIVATE to src/render: HUD text as coloured triangles, from stb_easy_font's bitmap glyphs.

#include <string>
#include <vector>

namespace tocsim::render {

/// Appends the glyph quads of `text` as triangles, 7 floats per vertex (x, y, 0, r, g, b, a) in
/// pixels from the top-left corner, each glyph pixel `scale` pixels wide. Returns the text width.
float AppendText(const std::string& text, float x_px, float y_px, float scale, const float rgba[4],
                 std::vector<float>* out);

/// Height of one text line in pixels at `scale`.
float TextLineHeight(float scale);

}  // namespace tocsim::render
