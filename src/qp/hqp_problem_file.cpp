#include "quadarm/qp/hqp_problem_file.h"

#include <cctype>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace quadarm::qp {
namespace {

constexpr const char* kMagic = "quadarm-hqp";
constexpr int kVersion = 1;
constexpr std::size_t kMaxShownChars = 40;  // of a found token in a message

// Text in a message on one line: control characters as '?'.
std::string oneLine(std::string text) {
  for (char& c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) c = '?';
  }
  return text;
}

// A found token as shown in a message: one line, and cut when long.
std::string shown(const std::string& text) {
  const std::string out = oneLine(text.substr(0, kMaxShownChars));
  return text.size() > kMaxShownChars ? out + "..." : out;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      default:
        out += c;
    }
  }
  return out + "\"";
}

void writeNumber(std::ostream& out, double v) {
  // Shortest form that parses back to the same double (std::to_chars guarantees the round trip).
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  out.write(buf, res.ptr - buf);
}

void writeRows(std::ostream& out, const char* keyword, const Eigen::MatrixXd& M,
               const Eigen::VectorXd& rhs, const std::vector<std::string>& labels) {
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    out << keyword << ' ' << quoted(labels.empty() ? std::string() : labels[i]) << ' ';
    writeNumber(out, rhs(i));
    for (Eigen::Index j = 0; j < M.cols(); ++j) {
      out << ' ';
      writeNumber(out, M(i, j));
    }
    out << '\n';
  }
}

struct Token {
  std::string text;
  int line = 0;
  bool quoted = false;
};

class Tokenizer {
 public:
  Tokenizer(std::string text, std::string source)
      : text_(std::move(text)), source_(std::move(source)) {}

  Token next() {
    skipSpaceAndComments();
    Token t;
    t.line = line_;
    if (pos_ >= text_.size()) return t;
    if (text_[pos_] == '"') {
      t.quoted = true;
      ++pos_;
      while (true) {
        if (pos_ >= text_.size()) fail(t.line, "a closing '\"'", "the end of the file");
        const char c = text_[pos_++];
        if (c == '"') break;
        if (c == '\n') ++line_;
        if (c != '\\') {
          t.text += c;
          continue;
        }
        if (pos_ >= text_.size()) fail(t.line, "an escaped character", "the end of the file");
        const char e = text_[pos_++];
        t.text += (e == 'n') ? '\n' : e;
      }
      return t;
    }
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_])) &&
           text_[pos_] != '#') {
      t.text += text_[pos_++];
    }
    return t;
  }

  Token expectWord(const std::string& expected) {
    Token t = next();
    if (t.quoted || t.text != expected) fail(t.line, std::string("'") + expected + "'", t);
    return t;
  }

  std::string expectString(const char* what) {
    Token t = next();
    if (!t.quoted) fail(t.line, what, t);
    return t.text;
  }

  // A count within [0, max]; `what` and `limit` (the bound as a phrase) are shown in a message.
  int expectInt(const std::string& what, int max, const std::string& limit = "") {
    Token t = next();
    int v = 0;
    const auto res = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
    if (t.quoted || t.text.empty() || res.ec != std::errc() ||
        res.ptr != t.text.data() + t.text.size() || v < 0) {
      fail(t.line, what, t);
    }
    if (v > max) {
      fail(t.line,
           what + " of at most " + std::to_string(max) +
               (limit.empty() ? std::string() : " (" + limit + ")") +
               ", the maximum of docs/hqp.md",
           t);
    }
    return v;
  }

  double expectNumber(const char* what) {
    Token t = next();
    double v = 0.0;
    const char* first = t.text.data();
    const char* last = first + t.text.size();
    if (first != last && *first == '+') ++first;  // from_chars does not take a leading '+'
    const auto res = std::from_chars(first, last, v);
    if (t.quoted || t.text.empty() || res.ec != std::errc() || res.ptr != last)
      fail(t.line, what, t);
    return v;
  }

  [[noreturn]] void fail(int line, const std::string& expected, const Token& found) const {
    fail(line, expected,
         found.text.empty() && !found.quoted ? std::string("the end of the file")
                                             : "'" + shown(found.text) + "'");
  }

  [[noreturn]] void fail(int line, const std::string& expected, const std::string& found) const {
    throw std::runtime_error(oneLine(source_) + ":" + std::to_string(line) + ": expected " +
                             expected + ", found " + found);
  }

 private:
  void skipSpaceAndComments() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else if (c == '#') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
  }

  std::string text_;
  std::string source_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

void readRows(Tokenizer& tok, const char* keyword, int rows, int n, Eigen::MatrixXd& M,
              Eigen::VectorXd& rhs, std::vector<std::string>& labels) {
  M.setZero(rows, n);
  rhs.setZero(rows);
  labels.assign(rows, std::string());
  bool any_label = false;
  const std::string value = std::string("a number in a '") + keyword + "' row";
  for (int i = 0; i < rows; ++i) {
    tok.expectWord(keyword);
    labels[i] = tok.expectString("a quoted row label");
    any_label = any_label || !labels[i].empty();
    rhs(i) = tok.expectNumber(value.c_str());
    for (int j = 0; j < n; ++j) M(i, j) = tok.expectNumber(value.c_str());
  }
  if (!any_label) labels.clear();
}

}  // namespace

void writeHqpProblem(std::ostream& out, const HqpProblem& problem) {
  const int n = problem.num_vars;
  for (std::size_t p = 0; p < problem.levels.size(); ++p) {
    const Task& t = problem.levels[p];
    const bool ok = (t.A.rows() == 0 || t.A.cols() == n) && t.b.size() == t.A.rows() &&
                    (t.D.rows() == 0 || t.D.cols() == n) && t.f.size() == t.D.rows() &&
                    (t.row_labels_eq.empty() ||
                     t.row_labels_eq.size() == static_cast<std::size_t>(t.A.rows())) &&
                    (t.row_labels_ineq.empty() ||
                     t.row_labels_ineq.size() == static_cast<std::size_t>(t.D.rows()));
    if (!ok) {
      throw std::invalid_argument("writeHqpProblem: level " + std::to_string(p) + " ('" + t.name +
                                  "') does not match " + std::to_string(n) +
                                  " variables or its row labels");
    }
  }
  out << "# quadarm HQP problem file (format: docs/hqp.md)\n";
  out << kMagic << ' ' << kVersion << '\n';
  out << "vars " << n << '\n';
  out << "levels " << problem.levels.size() << '\n';
  for (const Task& t : problem.levels) {
    out << "level " << quoted(t.name) << " eq " << t.A.rows() << " ineq " << t.D.rows() << '\n';
    writeRows(out, "eq", t.A, t.b, t.row_labels_eq);
    writeRows(out, "ineq", t.D, t.f, t.row_labels_ineq);
  }
  out << "end\n";
}

void writeHqpProblemFile(const std::string& path, const HqpProblem& problem) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot open '" + path + "' for writing");
  writeHqpProblem(out, problem);
  out.flush();
  if (!out) throw std::runtime_error("failed writing '" + path + "'");
}

HqpProblem readHqpProblem(std::istream& in, const std::string& source_name) {
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  Tokenizer tok(std::move(text), source_name);
  tok.expectWord(kMagic);
  const Token version = tok.next();
  if (version.text != std::to_string(kVersion)) {
    tok.fail(version.line, "format version " + std::to_string(kVersion), version);
  }
  HqpProblem problem;
  tok.expectWord("vars");
  problem.num_vars = tok.expectInt("the number of variables", kMaxHqpVars);
  tok.expectWord("levels");
  const int num_levels = tok.expectInt("the number of levels", kMaxHqpLevels);
  problem.levels.resize(num_levels);
  int eq_left = kMaxHqpEqRows, ineq_left = kMaxHqpIneqRows;  // what the totals still allow
  for (Task& t : problem.levels) {
    tok.expectWord("level");
    t.name = tok.expectString("a quoted level name");
    tok.expectWord("eq");
    const int m = tok.expectInt("a number of equality rows", eq_left,
                                std::to_string(kMaxHqpEqRows) + " over all levels");
    eq_left -= m;
    tok.expectWord("ineq");
    const int l = tok.expectInt("a number of inequality rows", ineq_left,
                                std::to_string(kMaxHqpIneqRows) + " over all levels");
    ineq_left -= l;
    readRows(tok, "eq", m, problem.num_vars, t.A, t.b, t.row_labels_eq);
    readRows(tok, "ineq", l, problem.num_vars, t.D, t.f, t.row_labels_ineq);
  }
  tok.expectWord("end");
  const Token rest = tok.next();
  if (!rest.text.empty() || rest.quoted)
    tok.fail(rest.line, "the end of the file after 'end'", rest);
  return problem;
}

HqpProblem readHqpProblemFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (!fs::is_regular_file(status)) {
    const std::string found = status.type() == fs::file_type::not_found ? "no file"
                              : fs::is_directory(status)                ? "a directory"
                              : error                                   ? error.message()
                                                                        : "a special file";
    throw std::runtime_error(oneLine(path) + ": expected a regular HQP problem file, found " +
                             found);
  }
  const std::uintmax_t bytes = fs::file_size(path, error);
  if (error || bytes > kMaxHqpFileBytes) {
    throw std::runtime_error(oneLine(path) + ": expected an HQP problem file of at most " +
                             std::to_string(kMaxHqpFileBytes) + " bytes, found " +
                             (error ? error.message() : std::to_string(bytes)));
  }
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open HQP problem file '" + oneLine(path) + "'");
  return readHqpProblem(in, path);
}

}  // namespace quadarm::qp
