// The PNG writer against the format: signature, chunk CRCs, and pixels recovered by zlib's own
// decoder. (The viewer's end-to-end test also reads a screenshot with matplotlib's PNG reader.)
#include "quadarm/render/png_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadarm/render/render_error.h"

namespace {

using quadarm::render::writePng;

std::uint32_t readU32(const std::vector<unsigned char>& b, std::size_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) |
         (std::uint32_t{b[at + 2]} << 8) | std::uint32_t{b[at + 3]};
}

std::vector<unsigned char> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(PngWriterTest, WritesAValidPngWithThePixels) {
  const int w = 7, h = 5;  // odd sizes: no row padding assumptions
  std::vector<unsigned char> rgb(3 * w * h);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<unsigned char>(i * 37 % 251);
  const std::string path = testing::TempDir() + "/png_" + std::to_string(::getpid()) + ".png";
  writePng(path, w, h, rgb);
  const std::vector<unsigned char> png = readFile(path);

  const std::vector<unsigned char> signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  ASSERT_GE(png.size(), signature.size());
  EXPECT_TRUE(std::equal(signature.begin(), signature.end(), png.begin()));

  std::map<std::string, std::vector<unsigned char>> chunks;
  std::vector<std::string> order;
  for (std::size_t at = 8; at + 12 <= png.size();) {
    const std::uint32_t length = readU32(png, at);
    const std::string type(png.begin() + at + 4, png.begin() + at + 8);
    ASSERT_LE(at + 12 + length, png.size());
    const uLong crc = crc32(0L, png.data() + at + 4, 4 + length);
    EXPECT_EQ(readU32(png, at + 8 + length), crc) << type;
    chunks[type].assign(png.begin() + at + 8, png.begin() + at + 8 + length);
    order.push_back(type);
    at += 12 + length;
  }
  EXPECT_EQ(order, (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
  const std::vector<unsigned char>& ihdr = chunks["IHDR"];
  ASSERT_EQ(ihdr.size(), 13u);
  EXPECT_EQ(readU32(ihdr, 0), 7u);
  EXPECT_EQ(readU32(ihdr, 4), 5u);
  EXPECT_EQ(ihdr[8], 8);  // bit depth
  EXPECT_EQ(ihdr[9], 2);  // truecolour

  std::vector<unsigned char> raw((3 * w + 1) * h);
  uLongf raw_size = raw.size();
  ASSERT_EQ(uncompress(raw.data(), &raw_size, chunks["IDAT"].data(), chunks["IDAT"].size()), Z_OK);
  ASSERT_EQ(raw_size, raw.size());
  for (int r = 0; r < h; ++r) {
    EXPECT_EQ(raw[r * (3 * w + 1)], 0) << "row " << r << " filter";
    for (int i = 0; i < 3 * w; ++i) {
      ASSERT_EQ(raw[r * (3 * w + 1) + 1 + i], rgb[r * 3 * w + i]) << "row " << r << " byte " << i;
    }
  }
  std::remove(path.c_str());
}

TEST(PngWriterTest, RejectsABufferOfTheWrongSize) {
  EXPECT_THROW(writePng(testing::TempDir() + "/never.png", 4, 4, std::vector<unsigned char>(47)),
               std::invalid_argument);
}

TEST(PngWriterTest, UnwritablePathThrowsNamingIt) {
  try {
    writePng("/nonexistent/dir/shot.png", 2, 2, std::vector<unsigned char>(12));
    FAIL() << "expected RenderError";
  } catch (const quadarm::render::RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/shot.png"), std::string::npos);
  }
}

}  // namespace
