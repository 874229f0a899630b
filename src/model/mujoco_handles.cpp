#include "quadarm/model/mujoco_handles.h"

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <set>
#include <vector>

#include "quadarm/model/input_file.h"

namespace quadarm::model {
namespace fs = std::filesystem;

namespace {

// An MJCF file is text of a few hundred kB at most; a larger one is not a model we wrote.
constexpr std::uintmax_t kMaxMjcfBytes = 16u << 20;
// Includes nest; MuJoCo itself refuses a file included twice, this bounds our own scan.
constexpr std::size_t kMaxMjcfFiles = 256;

struct FileAttribute {
  std::string element;  // e.g. "include", "mesh", "compiler"
  std::string name;     // "file", "meshdir", ...
  std::string value;
};

// The attributes of `names` in every element of an XML text, comments skipped. A scan, not a
// parser: MuJoCo's own parser reports malformed XML afterwards; this only finds the files MuJoCo
// will open, so that they can be checked before it blocks on one.
std::vector<FileAttribute> fileAttributes(const std::string& xml) {
  std::vector<FileAttribute> out;
  std::size_t pos = 0;
  while ((pos = xml.find('<', pos)) != std::string::npos) {
    if (xml.compare(pos, 4, "<!--") == 0) {
      const std::size_t end = xml.find("-->", pos + 4);
      if (end == std::string::npos) break;
      pos = end + 3;
      continue;
    }
    const std::size_t end = xml.find('>', pos);
    if (end == std::string::npos) break;
    const std::string tag = xml.substr(pos + 1, end - pos - 1);
    pos = end + 1;
    std::size_t i = 0;
    while (i < tag.size() && !std::isspace(static_cast<unsigned char>(tag[i]))) ++i;
    const std::string element = tag.substr(0, i);
    while (i < tag.size()) {
      while (i < tag.size() && std::isspace(static_cast<unsigned char>(tag[i]))) ++i;
      const std::size_t name_start = i;
      while (i < tag.size() && tag[i] != '=' && !std::isspace(static_cast<unsigned char>(tag[i])))
        ++i;
      const std::string name = tag.substr(name_start, i - name_start);
      while (i < tag.size() && std::isspace(static_cast<unsigned char>(tag[i]))) ++i;
      if (i >= tag.size() || tag[i] != '=') continue;
      ++i;
      while (i < tag.size() && std::isspace(static_cast<unsigned char>(tag[i]))) ++i;
      if (i >= tag.size() || (tag[i] != '"' && tag[i] != '\'')) continue;
      const char quote = tag[i++];
      const std::size_t value_end = tag.find(quote, i);
      if (value_end == std::string::npos) break;
      const std::string value = tag.substr(i, value_end - i);
      i = value_end + 1;
      if (name == "file" || name == "meshdir" || name == "texturedir" || name == "assetdir") {
        out.push_back({element, name, value});
      }
    }
  }
  return out;
}

[[noreturn]] void failNotRegular(const std::string& model, const std::string& what,
                                 const std::string& path, const std::string& found) {
  throw ModelError(model + ": " + what + " '" + path + "': expected a regular file, found " +
                   oneLine(found));
}

std::string readText(const std::string& model, const std::string& what, const fs::path& path) {
  if (const auto problem = notARegularFile(path.string())) {
    failNotRegular(model, what, path.string(), *problem);
  }
  std::error_code error;
  const std::uintmax_t bytes = fs::file_size(path, error);
  if (error || bytes > kMaxMjcfBytes) {
    throw ModelError(model + ": " + what + " '" + path.string() +
                     "': expected an MJCF file of at most 16 MiB, found " +
                     (error ? oneLine(error.message()) : std::to_string(bytes) + " bytes"));
  }
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// MuJoCo opens every file a model names (the model, its <include>s, meshes, textures, height
// fields) with a plain fopen, which blocks forever on a FIFO. Each include (relative to the main
// file's directory, as MuJoCo resolves them) is checked and scanned in turn; any other file
// attribute is checked where it names an existing path (relative to the main directory or to its
// meshdir/texturedir/assetdir). Files that do not exist are left to MuJoCo to report.
void checkReferencedFiles(const std::string& model_path) {
  const fs::path main_dir = fs::path(model_path).parent_path();
  std::vector<fs::path> pending{fs::path(model_path)};
  std::set<std::string> seen{fs::path(model_path).lexically_normal().string()};
  std::vector<fs::path> asset_dirs{main_dir};
  std::vector<std::string> asset_files;
  while (!pending.empty()) {
    const fs::path file = pending.back();
    pending.pop_back();
    const std::string what = file == fs::path(model_path) ? "model file" : "included file";
    for (const FileAttribute& a : fileAttributes(readText(model_path, what, file))) {
      if (a.name != "file") {
        asset_dirs.push_back(main_dir / a.value);
      } else if (a.element == "include") {
        const fs::path included = main_dir / a.value;
        if (!seen.insert(included.lexically_normal().string()).second) continue;
        if (seen.size() > kMaxMjcfFiles) {
          throw ModelError(model_path + ": <include>: expected at most 256 files, found more");
        }
        if (const auto problem = notARegularFile(included.string())) {
          failNotRegular(model_path, "<include> file", included.string(), *problem);
        }
        pending.push_back(included);
      } else {
        asset_files.push_back(a.value);
      }
    }
  }
  for (const std::string& asset : asset_files) {
    for (const fs::path& dir : asset_dirs) {
      const fs::path candidate = dir / asset;
      const auto problem = notARegularFile(candidate.string());
      if (problem && *problem != "no file") {
        failNotRegular(model_path, "asset file", candidate.string(), *problem);
      }
    }
  }
}

// MuJoCo's default handlers print to stdout and append to MUJOCO_LOG.TXT in the working
// directory (an output file nobody asked for); on an error they wait for Enter and exit(1), which
// a script reads as "an expectation failed". Here a warning is one line on stderr, and an error
// (which MuJoCo does not let its caller recover from) is an internal error: one line, exit 3, as
// the tools' last-resort handlers report.
void onMujocoWarning(const char* message) {
  std::fprintf(stderr, "[mujoco] warning: %s\n", oneLine(message).c_str());
}
void onMujocoError(const char* message) {
  std::fprintf(stderr, "internal error: MuJoCo: %s\n", oneLine(message).c_str());
  std::exit(3);
}

void installMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = onMujocoWarning;
    mju_user_error = onMujocoError;
  });
}

}  // namespace

MjModelPtr loadMjcf(const std::string& path) {
  installMujocoHandlers();
  if (const auto problem = notARegularFile(path)) {
    if (*problem == "no file") throw ModelError(oneLine(path) + ": model file not found");
    failNotRegular(oneLine(path), "model file", oneLine(path), *problem);
  }
  checkReferencedFiles(path);
  char error[1024] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (m == nullptr) {
    throw ModelError(path + ": MuJoCo could not load the model: " + oneLine(error));
  }
  return MjModelPtr(m);
}

MjDataPtr makeData(const mjModel* m) {
  mjData* d = mj_makeData(m);
  if (d == nullptr) throw ModelError("mj_makeData failed");
  return MjDataPtr(d);
}

}  // namespace quadarm::model
