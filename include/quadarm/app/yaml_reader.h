#pragma once
// Typed, validating access to a YAML document: every failure is an InputError of one line,
//   FILE:LINE: field 'a.b.c': expected <what>, found <what>
// so the user can go straight to the mistake.
#include <initializer_list>
#include <string>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include "quadarm/app/input_error.h"

namespace quadarm::app {

// A scenario is a page of text; a larger file is not one (and would only cost memory).
inline constexpr long kMaxYamlBytes = 1L << 20;
// Nodes visited when the parsed tree is checked. Aliases share nodes, so a small file can name
// an exponential number of them ("billion laughs"); this bounds the check's work.
inline constexpr long kMaxYamlNodes = 100000;

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  // Parses the file; throws InputError for a path that is not a regular file, a file over
  // kMaxYamlBytes, a syntax error, a second document, a key given twice in a map, a key that is
  // not a plain scalar, or text that is not UTF-8: all found here, before any field is read.
  YAML::Node parseFile() const;

  [[noreturn]] void fail(const YAML::Node& node, const std::string& field,
                         const std::string& expected, const std::string& found) const;

  // Rejects keys not in `allowed`, and a node that is not a map.
  void requireMap(const YAML::Node& node, const std::string& field,
                  std::initializer_list<const char*> allowed) const;

  double number(const YAML::Node& node, const std::string& field, double min, double max) const;
  // A whole number within [min, max] (rates, counts, versions): '500.0000001' is refused.
  long integer(const YAML::Node& node, const std::string& field, long min, long max) const;
  bool boolean(const YAML::Node& node, const std::string& field) const;
  std::string string(const YAML::Node& node, const std::string& field) const;
  // One of `choices`; returns its index.
  int choice(const YAML::Node& node, const std::string& field,
             std::initializer_list<const char*> choices) const;
  // A sequence of exactly N numbers, each within [min, max].
  template <int N>
  Eigen::Matrix<double, N, 1> vector(const YAML::Node& node, const std::string& field, double min,
                                     double max) const {
    if (!node.IsSequence() || node.size() != static_cast<std::size_t>(N)) {
      fail(node, field, "a list of " + std::to_string(N) + " numbers", describe(node));
    }
    Eigen::Matrix<double, N, 1> out;
    for (int i = 0; i < N; ++i) {
      out[i] = number(node[i], field + "[" + std::to_string(i) + "]", min, max);
    }
    return out;
  }

  // What was found, for a message: "nothing", "'text'" (one line, long text cut), "a list of N",
  // "a map".
  static std::string describe(const YAML::Node& node);
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace quadarm::app
