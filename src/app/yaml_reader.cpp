#include "quadarm/app/yaml_reader.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "quadarm/model/input_file.h"

namespace quadarm::app {
namespace {

constexpr std::size_t kMaxQuotedChars = 60;  // of a found value in a message

// Checks the whole parsed tree once, so that no later read sees a duplicate key (yaml-cpp keeps
// both and returns the first), a key that is a list or a map, or bytes that are not UTF-8.
class TreeCheck {
 public:
  explicit TreeCheck(const YamlReader& in) : in_(in) {}

  void check(const YAML::Node& node, const std::string& field) {
    if (++visited_ > kMaxYamlNodes) {
      in_.fail(node, field.empty() ? "(top level)" : field,
               "at most " + std::to_string(kMaxYamlNodes) + " YAML nodes (aliases included)",
               "more");
    }
    if (node.IsScalar()) {
      requireUtf8(node, field);
    } else if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) {
        check(node[i], field + "[" + std::to_string(i) + "]");
      }
    } else if (node.IsMap()) {
      std::set<std::string> keys;
      for (const auto& kv : node) {
        if (!kv.first.IsScalar()) {
          in_.fail(kv.first, field.empty() ? "(top level)" : field, "a plain key",
                   YamlReader::describe(kv.first));
        }
        requireUtf8(kv.first, field);
        const std::string key = kv.first.Scalar();
        const std::string path = field.empty() ? key : field + "." + key;
        if (!keys.insert(key).second) {
          in_.fail(kv.first, path, "each key once", "'" + key + "' a second time");
        }
        check(kv.second, path);
      }
    }
  }

 private:
  void requireUtf8(const YAML::Node& node, const std::string& field) const {
    if (!model::isValidUtf8(node.Scalar())) {
      in_.fail(node, field.empty() ? "(top level)" : field, "UTF-8 text",
               "bytes that are not UTF-8");
    }
  }

  const YamlReader& in_;
  long visited_ = 0;
};

}  // namespace

YAML::Node YamlReader::parseFile() const {
  if (const auto problem = model::notARegularFile(file_)) {
    if (*problem == "no file") {
      throw InputError(model::oneLine(file_) + ": file not found (expected a YAML scenario file)");
    }
    throw InputError(model::oneLine(file_) + ": expected a regular file (a YAML scenario), found " +
                     *problem);
  }
  std::error_code error;
  const std::uintmax_t bytes = std::filesystem::file_size(file_, error);
  if (error || bytes > static_cast<std::uintmax_t>(kMaxYamlBytes)) {
    throw InputError(model::oneLine(file_) + ": expected a scenario file of at most " +
                     std::to_string(kMaxYamlBytes) + " bytes, found " +
                     (error ? model::oneLine(error.message()) : std::to_string(bytes)));
  }
  std::vector<YAML::Node> documents;
  try {
    std::ifstream stream(file_);
    if (!stream) {
      throw InputError(model::oneLine(file_) + ": expected a readable file, found no permission");
    }
    documents = YAML::LoadAll(stream);
  } catch (const YAML::Exception& e) {
    throw InputError(model::oneLine(file_) + ":" + std::to_string(e.mark.line + 1) +
                     ": malformed YAML: " + model::oneLine(e.msg));
  }
  if (documents.size() > 1) {
    fail(documents[1], "(document 2)", "one YAML document",
         std::to_string(documents.size()) + " documents");
  }
  const YAML::Node root = documents.empty() ? YAML::Node() : documents.front();
  TreeCheck(*this).check(root, "");
  return root;
}

std::string YamlReader::describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) {
    std::string text = model::oneLine(node.Scalar());
    if (text.size() > kMaxQuotedChars) {
      std::size_t cut = kMaxQuotedChars;
      // Never cut inside a UTF-8 sequence (continuation bytes are 10xxxxxx).
      while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
      text = text.substr(0, cut) + "...";
    }
    return "'" + text + "'";
  }
  if (node.IsSequence()) return "a list of " + std::to_string(node.size());
  return "a map";
}

void YamlReader::fail(const YAML::Node& node, const std::string& field, const std::string& expected,
                      const std::string& found) const {
  std::ostringstream msg;
  msg << model::oneLine(file_);
  if (node.IsDefined() && node.Mark().line >= 0) msg << ":" << node.Mark().line + 1;
  msg << ": field '" << model::oneLine(field) << "': expected " << expected << ", found "
      << model::oneLine(found);
  throw InputError(msg.str());
}

void YamlReader::requireMap(const YAML::Node& node, const std::string& field,
                            std::initializer_list<const char*> allowed) const {
  if (!node.IsMap()) fail(node, field.empty() ? "(top level)" : field, "a map", describe(node));
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    bool known = false;
    std::string list;
    for (const char* a : allowed) {
      known = known || key == a;
      list += (list.empty() ? "" : ", ") + std::string(a);
    }
    if (!known) {
      fail(kv.first, field.empty() ? key : field + "." + key, "one of the keys {" + list + "}",
           "unknown key '" + key + "'");
    }
  }
}

double YamlReader::number(const YAML::Node& node, const std::string& field, double min,
                          double max) const {
  double value = 0.0;
  bool ok = node.IsScalar();
  if (ok) {
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  std::ostringstream range;
  range << "a number in [" << min << ", " << max << "]";
  if (!ok || !std::isfinite(value)) fail(node, field, range.str(), describe(node));
  if (value < min || value > max) fail(node, field, range.str(), describe(node));
  return value;
}

long YamlReader::integer(const YAML::Node& node, const std::string& field, long min,
                         long max) const {
  const std::string range =
      "a whole number in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  // Read as a number first (so '5e2' is 500), then demand that it is whole and in range.
  double value = 0.0;
  bool ok = node.IsScalar();
  if (ok) {
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok || !std::isfinite(value) || value != std::floor(value) ||
      value < static_cast<double>(min) || value > static_cast<double>(max)) {
    fail(node, field, range, describe(node));
  }
  return static_cast<long>(value);
}

bool YamlReader::boolean(const YAML::Node& node, const std::string& field) const {
  if (node.IsScalar()) {
    const std::string& s = node.Scalar();
    if (s == "true") return true;
    if (s == "false") return false;
  }
  fail(node, field, "true or false", describe(node));
}

std::string YamlReader::string(const YAML::Node& node, const std::string& field) const {
  if (!node.IsScalar() || node.Scalar().empty()) fail(node, field, "a text", describe(node));
  return node.Scalar();
}

int YamlReader::choice(const YAML::Node& node, const std::string& field,
                       std::initializer_list<const char*> choices) const {
  const std::string value = node.IsScalar() ? node.Scalar() : std::string();
  std::string list;
  int index = 0;
  for (const char* c : choices) {
    if (value == c) return index;
    list += (list.empty() ? "" : ", ") + std::string(c);
    ++index;
  }
  fail(node, field, "one of {" + list + "}", describe(node));
}

}  // namespace quadarm::app
