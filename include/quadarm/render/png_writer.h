#pragma once
// Writes an RGB image as a PNG file (8-bit truecolour, zlib-compressed): the viewer's screenshot.
#include <string>
#include <vector>

namespace quadarm::render {

// `rgb` holds width * height * 3 bytes, rows from the top. Throws RenderError naming the path
// when the file cannot be written, std::invalid_argument for a buffer of the wrong size.
void writePng(const std::string& path, int width, int height,
              const std::vector<unsigned char>& rgb);

}  // namespace quadarm::render
