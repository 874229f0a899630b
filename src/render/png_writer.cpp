#include "quadarm/render/png_writer.h"

#include <zlib.h>

#include <array>
#include <cstdint>
#include <fstream>
#include <stdexcept>

#include "quadarm/render/render_error.h"

namespace quadarm::render {
namespace {

void putU32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out.push_back(static_cast<unsigned char>(v >> shift));
}

// A PNG chunk: length, type, data, CRC-32 of type and data.
void putChunk(std::vector<unsigned char>& out, const char (&type)[5],
              const std::vector<unsigned char>& data) {
  putU32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t type_at = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  const uLong crc = crc32(0L, out.data() + type_at, static_cast<uInt>(4 + data.size()));
  putU32(out, static_cast<std::uint32_t>(crc));
}

}  // namespace

void writePng(const std::string& path, int width, int height,
              const std::vector<unsigned char>& rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != 3u * width * height) {
    throw std::invalid_argument("writePng: expected " + std::to_string(width) + " x " +
                                std::to_string(height) + " x 3 bytes, found " +
                                std::to_string(rgb.size()));
  }
  // Each row is prefixed by its filter type; 0 (none) keeps the encoder trivial.
  const std::size_t row_bytes = 3u * width;
  std::vector<unsigned char> raw;
  raw.reserve((row_bytes + 1) * height);
  for (int r = 0; r < height; ++r) {
    raw.push_back(0);
    raw.insert(raw.end(), rgb.begin() + r * row_bytes, rgb.begin() + (r + 1) * row_bytes);
  }
  uLongf packed_size = compressBound(raw.size());
  std::vector<unsigned char> packed(packed_size);
  if (compress2(packed.data(), &packed_size, raw.data(), raw.size(), Z_BEST_SPEED) != Z_OK) {
    throw RenderError("PNG '" + path + "': zlib compression failed");
  }
  packed.resize(packed_size);

  std::vector<unsigned char> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<unsigned char> header;
  putU32(header, static_cast<std::uint32_t>(width));
  putU32(header, static_cast<std::uint32_t>(height));
  const std::array<unsigned char, 5> format = {8, 2, 0, 0, 0};  // 8 bit, truecolour, no interlace
  header.insert(header.end(), format.begin(), format.end());
  putChunk(png, "IHDR", header);
  putChunk(png, "IDAT", packed);
  putChunk(png, "IEND", {});

  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  out.close();
  if (!out) throw RenderError("PNG '" + path + "': cannot write the file");
}

}  // namespace quadarm::render
