#pragma once
// An output file that appears only when complete: written to a temporary name beside the target
// and renamed over it on commit(); removed if never committed (an error, an exception), so a
// failed run leaves no half-written files.
#include <fstream>
#include <string>
#include <vector>

namespace quadarm::app {

// A path the run reads or writes, with what it is ("the scenario file", "--metrics").
struct NamedPath {
  std::string what;
  std::string path;
};

// Empty when every output is a file of its own: not one of the inputs (writing there would
// destroy it) and not another output (two writers of one file). Otherwise the one-line message
// naming the flag, the path and what it clashes with. Paths are compared after resolving
// symlinks and "..", and as files (hard links).
std::string outputPathError(const std::vector<NamedPath>& inputs,
                            const std::vector<NamedPath>& outputs);

class OutputFile {
 public:
  // Throws InputError when the target's directory does not exist or cannot be written, or the
  // target exists and is not a regular file.
  explicit OutputFile(const std::string& path, const std::string& what);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  std::ofstream& stream() { return stream_; }
  // Flushes, closes and renames into place; throws InputError (and leaves nothing) on failure.
  void commit();

 private:
  std::string path_;
  std::string what_;
  std::string temp_path_;
  std::ofstream stream_;
  bool committed_ = false;
};

}  // namespace quadarm::app
