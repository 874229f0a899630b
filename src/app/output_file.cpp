#include "quadarm/app/output_file.h"

#include <unistd.h>

#include <filesystem>

#include "quadarm/app/input_error.h"

namespace quadarm::app {
namespace fs = std::filesystem;

OutputFile::OutputFile(const std::string& path, const std::string& what) : path_(path) {
  const fs::path dir =
      fs::path(path).has_parent_path() ? fs::path(path).parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) {
    throw InputError(what + " '" + path + "': expected an existing directory '" + dir.string() +
                     "', found none");
  }
  if (fs::is_directory(path)) {
    throw InputError(what + " '" + path + "': expected a file name, found a directory");
  }
  temp_path_ = path + ".partial-" + std::to_string(::getpid());
  stream_.open(temp_path_, std::ios::out | std::ios::trunc);
  if (!stream_) throw InputError(what + " '" + path + "': cannot write in '" + dir.string() + "'");
  stream_.precision(10);
}

OutputFile::~OutputFile() {
  if (!committed_) {
    stream_.close();
    std::error_code ignored;
    fs::remove(temp_path_, ignored);
  }
}

void OutputFile::commit() {
  stream_.flush();
  stream_.close();
  fs::rename(temp_path_, path_);
  committed_ = true;
}

}  // namespace quadarm::app
