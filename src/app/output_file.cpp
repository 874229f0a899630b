#include "quadarm/app/output_file.h"

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "quadarm/app/input_error.h"
#include "quadarm/model/input_file.h"

namespace quadarm::app {
namespace fs = std::filesystem;

namespace {

// A path's identity for comparing inputs and outputs: the canonical form of its existing part
// (symlinks resolved, "." and ".." folded) joined with the rest. On a path the system cannot
// resolve at all (a loop of symlinks) the absolute, lexically normal form.
fs::path identity(const std::string& path) {
  std::error_code error;
  fs::path p = fs::weakly_canonical(path, error);
  if (!error) return p;
  p = fs::absolute(path, error);
  return error ? fs::path(path).lexically_normal() : p.lexically_normal();
}

bool samePath(const std::string& a, const std::string& b) {
  if (identity(a) == identity(b)) return true;
  std::error_code error;  // hard links, bind mounts: the same file under another name
  return fs::equivalent(a, b, error) && !error;
}

}  // namespace

std::string outputPathError(const std::vector<NamedPath>& inputs,
                            const std::vector<NamedPath>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const NamedPath& out = outputs[i];
    for (const NamedPath& in : inputs) {
      if (samePath(out.path, in.path)) {
        return out.what + " '" + model::oneLine(out.path) +
               "': expected a path that is not an input of the run, found the " + in.what;
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (samePath(out.path, outputs[j].path)) {
        return out.what + " '" + model::oneLine(out.path) +
               "': expected a path of its own, found the same file as " + outputs[j].what;
      }
    }
  }
  return {};
}

OutputFile::OutputFile(const std::string& path, const std::string& what)
    : path_(path), what_(what) {
  const std::string shown = what + " '" + model::oneLine(path) + "'";
  if (path.empty()) throw InputError(what + ": expected a file name, found an empty path");
  const fs::path dir =
      fs::path(path).has_parent_path() ? fs::path(path).parent_path() : fs::path(".");
  std::error_code error;
  const fs::file_status dir_status = fs::status(dir, error);
  if (!fs::is_directory(dir_status)) {
    throw InputError(shown + ": expected an existing directory '" + model::oneLine(dir.string()) +
                     "', found " +
                     (error && dir_status.type() != fs::file_type::not_found
                          ? model::oneLine(error.message())
                          : std::string(fs::exists(dir_status) ? "another file" : "none")));
  }
  // The target may be new or a regular file to replace; anything else (a directory, a FIFO, a
  // device such as /dev/null, which the rename below would replace) is refused.
  const fs::file_status target = fs::status(path, error);
  if (target.type() != fs::file_type::not_found) {
    if (const auto problem = model::notARegularFile(path)) {
      throw InputError(shown + ": expected a regular file or a new file name, found " + *problem);
    }
  }
  temp_path_ = path + ".partial-" + std::to_string(::getpid());
  stream_.open(temp_path_, std::ios::out | std::ios::trunc);
  if (!stream_) {
    throw InputError(shown + ": expected a writable file in '" + model::oneLine(dir.string()) +
                     "', found it cannot be created");
  }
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
  const bool written = static_cast<bool>(stream_);
  stream_.close();
  std::error_code error;
  if (written) fs::rename(temp_path_, path_, error);
  if (!written || error) {
    fs::remove(temp_path_, error);
    throw InputError(what_ + " '" + model::oneLine(path_) +
                     "': expected the file to be written, found " +
                     (written ? model::oneLine(error.message()) : "a write error (disk full?)"));
  }
  committed_ = true;
}

}  // namespace quadarm::app
