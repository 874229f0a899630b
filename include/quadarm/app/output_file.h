#pragma once
// An output file that appears only when complete: written to a temporary name beside the target
// and renamed over it on commit(); removed if never committed (an error, an exception), so a
// failed run leaves no half-written files.
#include <fstream>
#include <string>

namespace quadarm::app {

class OutputFile {
 public:
  // Throws InputError when the target's directory does not exist or cannot be written.
  explicit OutputFile(const std::string& path, const std::string& what);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  std::ofstream& stream() { return stream_; }
  void commit();  // flushes, closes and renames into place

 private:
  std::string path_;
  std::string temp_path_;
  std::ofstream stream_;
  bool committed_ = false;
};

}  // namespace quadarm::app
