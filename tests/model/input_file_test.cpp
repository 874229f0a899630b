// The input-file checks: what a path is found to be, one-line folding, and UTF-8 validity
// against the definition (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF).
#include "quadarm/model/input_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

namespace quadarm::model {
namespace {
namespace fs = std::filesystem;

TEST(InputFileTest, NamesWhatIsFoundInsteadOfAFile) {
  const fs::path dir = fs::path(testing::TempDir()) / "input_file_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "f.txt") << "x";
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  fs::create_symlink(dir / "b", dir / "a");
  fs::create_symlink(dir / "a", dir / "b");
  EXPECT_EQ(notARegularFile((dir / "f.txt").string()), std::nullopt);
  EXPECT_EQ(notARegularFile((dir / "missing").string()), "no file");
  EXPECT_EQ(notARegularFile(dir.string()), "a directory");
  EXPECT_EQ(notARegularFile((dir / "fifo").string()), "a FIFO");
  EXPECT_EQ(notARegularFile("/dev/null"), "a character device");
  EXPECT_EQ(notARegularFile(""), "an empty path");
  EXPECT_EQ(notARegularFile((dir / "a").string()),
            std::error_code(ELOOP, std::generic_category()).message());
  EXPECT_EQ(notARegularFile((dir / std::string(300, 'x')).string()),
            std::error_code(ENAMETOOLONG, std::generic_category()).message());
  fs::remove_all(dir);
}

TEST(InputFileTest, OneLineFoldsLineBreaksAndControlCharacters) {
  EXPECT_EQ(oneLine("XML Error: x\n\nElement 'b', line 3\n"), "XML Error: x Element 'b', line 3");
  EXPECT_EQ(oneLine("a\tb\r\nc"), "a b c");
  EXPECT_EQ(oneLine("\n\nplain"), "plain");
  EXPECT_EQ(oneLine("caf\xc3\xa9"), "caf\xc3\xa9");  // UTF-8 bytes are not control characters
}

TEST(InputFileTest, Utf8ValidityFollowsRfc3629) {
  for (const char* valid : {"", "ascii", "caf\xc3\xa9", "\xe2\x82\xac", "\xf0\x9f\x98\x80",
                            "\xf4\x8f\xbf\xbf" /* U+10FFFF */, "\xed\x9f\xbf" /* U+D7FF */}) {
    EXPECT_TRUE(isValidUtf8(valid)) << valid;
  }
  for (const char* invalid :
       {"\xff", "\xfe", "\x80", "ab\xc3", "\xe2\x82", "\xc0\xaf", "\xe0\x80\xaf",
        "\xf0\x80\x80\xaf" /* overlong '/' */, "\xed\xa0\x80" /* U+D800 */,
        "\xf4\x90\x80\x80" /* > U+10FFFF */, "\xc3\x28", "\xf8\x88\x80\x80\x80"}) {
    EXPECT_FALSE(isValidUtf8(invalid)) << invalid;
  }
}

}  // namespace
}  // namespace quadarm::model
