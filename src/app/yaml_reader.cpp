#include "quadarm/app/yaml_reader.h"

#include <cmath>
#include <filesystem>
#include <sstream>

namespace quadarm::app {

YAML::Node YamlReader::parseFile() const {
  if (!std::filesystem::is_regular_file(file_)) {
    throw InputError(file_ + ": file not found (expected a YAML scenario file)");
  }
  try {
    return YAML::LoadFile(file_);
  } catch (const YAML::Exception& e) {
    throw InputError(file_ + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
}

std::string YamlReader::describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list of " + std::to_string(node.size());
  return "a map";
}

void YamlReader::fail(const YAML::Node& node, const std::string& field, const std::string& expected,
                      const std::string& found) const {
  std::ostringstream msg;
  msg << file_;
  if (node.IsDefined() && node.Mark().line >= 0) msg << ":" << node.Mark().line + 1;
  msg << ": field '" << field << "': expected " << expected << ", found " << found;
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
