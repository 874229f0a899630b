// Issue 12: every input that the fuzzing of the tools found mishandled (data loss, aborts, silent
// acceptance, hangs, multi-line messages), end to end through the real binaries. Each must give
// the bad-input contract: exit 2, exactly one line (on stderr, nothing on stdout), no output file
// left behind, and no input changed; never a signal, never a hang (each run has a timeout).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "process.h"

namespace {
namespace fs = std::filesystem;
using quadarm::test::ProcessResult;
using quadarm::test::runProcess;

constexpr double kTimeout_s = 30.0;  // a valid 0.02 s run takes well under a second

const char* const kShort = "format_version: 1\nscene: flat\nduration_s: 0.02\n";

// What a directory holds: each entry's name and, for a regular file, its bytes; other kinds
// (FIFOs, symlinks) by type only, so that taking the snapshot never blocks or follows a loop.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const fs::file_status s = e.symlink_status();
    std::string& v = out[e.path().filename().string()];
    if (fs::is_regular_file(s)) {
      std::ifstream in(e.path(), std::ios::binary);
      std::ostringstream bytes;
      bytes << in.rdbuf();
      v = bytes.str();
    } else {
      v = "<type " + std::to_string(static_cast<int>(s.type())) + ">";
    }
  }
  return out;
}

class BadInputTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::path(testing::TempDir()) /
        ("cli_input_" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string file(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string fifo(const std::string& name) const {
    const std::string p = path(name);
    EXPECT_EQ(::mkfifo(p.c_str(), 0600), 0);
    return p;
  }
  std::string symlinkLoop() const {
    fs::create_symlink(dir_ / "loop_b", dir_ / "loop_a");
    fs::create_symlink(dir_ / "loop_a", dir_ / "loop_b");
    return path("loop_a");
  }
  // A name with a component longer than any filesystem allows (NAME_MAX is 255).
  std::string tooLong(const std::string& ext) const { return path(std::string(300, 'x') + ext); }

  // Runs `tool args` on bad input and checks the whole contract; `fragment` must be in the line.
  void expectRefused(const std::string& tool, const std::vector<std::string>& args,
                     const std::string& fragment) const {
    const auto before = snapshot(dir_);
    std::vector<std::string> argv{tool};
    argv.insert(argv.end(), args.begin(), args.end());
    const ProcessResult r = runProcess(argv, kTimeout_s);
    std::string shown;
    for (const std::string& a : args) shown.append(" ").append(a, 0, 80);
    SCOPED_TRACE("args:" + shown);
    EXPECT_FALSE(r.timed_out);
    EXPECT_EQ(r.signal, 0);
    EXPECT_TRUE(r.exited);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(quadarm::test::countLines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
    EXPECT_EQ(snapshot(dir_), before) << "an output was left or an input changed";
  }
  void expectQuadarmRefuses(const std::vector<std::string>& args,
                            const std::string& fragment) const {
    expectRefused(QUADARM_CLI, args, fragment);
  }

  fs::path dir_;
};

TEST_F(BadInputTest, AnOutputThatIsAnInputIsRefused) {
  const std::string s = file("s.yaml", kShort);
  expectQuadarmRefuses({"run", s, "--metrics", s},
                       "--metrics '" + s +
                           "': expected a path that is not an input of the run, "
                           "found the scenario file");
  expectQuadarmRefuses({"run", s, "--log", s}, "found the scenario file");
  // The same file by another spelling.
  expectQuadarmRefuses({"run", s, "--log", (dir_ / "." / "s.yaml").string()},
                       "found the scenario file");
  const std::string scene = std::string(QUADARM_MODELS_DIR) + "/scenes/flat.xml";
  expectQuadarmRefuses({"run", s, "--metrics", scene}, "found the scene file");
  expectQuadarmRefuses({"run", s, "--log", std::string(QUADARM_MODELS_DIR) + "/quadarm.xml"},
                       "found the robot file");
}

TEST_F(BadInputTest, TwoOutputsOnOneFileAreRefused) {
  const std::string s = file("s.yaml", kShort);
  expectQuadarmRefuses({"run", s, "--metrics", path("x.out"), "--log", path("x.out")},
                       "--log '" + path("x.out") +
                           "': expected a path of its own, found the same "
                           "file as --metrics");
}

TEST_F(BadInputTest, DurationFlagIsCheckedLikeTheFileField) {
  const std::string s = file("s.yaml", kShort);
  for (const char* bad : {"nan", "1e308", "1e9", "1e-300", "inf", "-1", "0", "0.001", "abc", ""}) {
    expectQuadarmRefuses({"run", s, "--duration", bad, "--metrics", path("m.json")},
                         std::string("--duration: expected a number of seconds in [0.002, 3600] "
                                     "(at least one control period at 500 Hz), found '") +
                             bad + "'");
  }
}

TEST_F(BadInputTest, FileDurationMustCoverOneControlPeriod) {
  // 1e-3 s was the old minimum: less than one 500 Hz period.
  const std::string s = file("s.yaml", "format_version: 1\nscene: flat\nduration_s: 0.001\n");
  expectQuadarmRefuses({"run", s, "--metrics", path("m.json")},
                       "s.yaml:3: field 'duration_s': expected a number in [0.002, 3600], "
                       "found '0.001'");
}

TEST_F(BadInputTest, AControllerFrictionAboveTheTerrainsIsRefused) {
  // The flat scene's ground has friction 0.6; friction_mu sets both modes' coefficient.
  const std::string s = file("s.yaml", std::string(kShort) +
                                           "initial: {mode: manipulation}\n"
                                           "controller: {type: wbc, wbc: {friction_mu: 0.65}}\n");
  expectQuadarmRefuses({"run", s, "--metrics", path("m.json")},
                       "s.yaml: field 'controller.wbc.friction_mu': expected at most the terrain's "
                       "friction coefficient 0.600000, found 0.650000");
}

TEST_F(BadInputTest, IntegerFlagsAreChecked) {
  const std::string s = file("s.yaml", kShort);
  expectQuadarmRefuses({"run", s, "--seed", "-1"},
                       "--seed: expected a whole number in [0, 4294967295], found '-1'");
  expectQuadarmRefuses({"run", s, "--seed", "4294967296"}, "--seed: expected a whole number");
  expectQuadarmRefuses({"run", s, "--seed", "1.5"}, "--seed: expected a whole number");
  expectQuadarmRefuses({"run", s, "--dump-hqp", path("d"), "--dump-every", "0"},
                       "--dump-every: expected a whole number in [1, 1000000000], found '0'");
}

TEST_F(BadInputTest, UnresolvablePathsAreInputErrors) {
  const std::string loop = symlinkLoop();
  const std::string s = file("s.yaml", kShort);
  for (const std::string& bad : {loop, tooLong(".yaml")}) {
    expectQuadarmRefuses({"run", bad}, "expected a regular file (a YAML scenario), found");
    expectQuadarmRefuses({"check", bad}, "expected a regular file (a YAML scenario), found");
    expectQuadarmRefuses({"info", "--model", bad}, "model file '");
    expectQuadarmRefuses({"run", s, "--metrics", bad},
                         "--metrics '" + bad + "': expected a regular file or a new file name");
    expectQuadarmRefuses({"run", s, "--log", bad}, "--log '");
  }
  expectQuadarmRefuses({"run", s, "--metrics", tooLong(".json")}, "--metrics '");
  // As the scene and the robot named in a scenario (paths relative to the scenario).
  const std::string long_name = std::string(300, 'x') + ".xml";
  for (const std::string& name : {std::string("loop_a"), long_name}) {
    const std::string scene =
        file("scene.yaml", "format_version: 1\nscene: ./" + name + "\nduration_s: 0.02\n");
    expectQuadarmRefuses({"check", scene}, "scene.yaml:2: field 'scene': expected a scene name");
    const std::string robot = file("robot.yaml", std::string(kShort) + "robot: " + name + "\n");
    expectQuadarmRefuses({"check", robot}, "robot.yaml:4: field 'robot': expected an MJCF file");
  }
}

TEST_F(BadInputTest, InvalidUtf8IsRefusedWhenRead) {
  const std::string s =
      file("s.yaml", "format_version: 1\nname: \"ab\xff\xfe\"\nscene: flat\nduration_s: 0.02\n");
  expectQuadarmRefuses({"run", s, "--metrics", path("m.json")},
                       "s.yaml:2: field 'name': expected UTF-8 text, found bytes that are not "
                       "UTF-8");
  // An overlong encoding of '/' and a UTF-16 surrogate are not UTF-8 either.
  const std::string t =
      file("t.yaml",
           "format_version: 1\ndescription: \"\xc0\xaf \xed\xa0\x80\"\nscene: flat\n"
           "duration_s: 0.02\n");
  expectQuadarmRefuses({"check", t}, "field 'description': expected UTF-8 text");
}

TEST_F(BadInputTest, ExpectationsAreTypedWhenRead) {
  const std::string a =
      file("a.yaml", std::string(kShort) + "expect: {fall_reason: {equals: 0}}\n");
  expectQuadarmRefuses({"run", a, "--metrics", path("m.json")},
                       "a.yaml:4: field 'expect.fall_reason': expected a number or true/false "
                       "metric (texts are not expectable), found the text metric 'fall_reason'");
  const std::string b = file("b.yaml", std::string(kShort) + "expect: {scenario: {equals: 0}}\n");
  expectQuadarmRefuses({"check", b}, "field 'expect.scenario': expected a number or true/false");
  const std::string c = file("c.yaml", std::string(kShort) + "expect: {fell: {max: 1}}\n");
  expectQuadarmRefuses({"check", c}, "field 'expect.fell': expected true or false");
  const std::string d = file("d.yaml", std::string(kShort) + "expect: {control_ticks: true}\n");
  expectQuadarmRefuses({"check", d}, "field 'expect.control_ticks': expected a map");
}

TEST_F(BadInputTest, DuplicateKeysAreRefused) {
  const std::string head = "format_version: 1\nscene: flat\n";
  struct Case {
    std::string text, fragment;
  };
  const Case cases[] = {
      {head + "duration_s: 1\nduration_s: 0.02\n",
       ":4: field 'duration_s': expected each key once, found 'duration_s' a second time"},
      {head + "scene: slope20\nduration_s: 0.02\n", ":3: field 'scene': expected each key once"},
      {"format_version: 1\n" + head + "duration_s: 0.02\n",
       ":2: field 'format_version': expected each key once"},
      {head + "duration_s: 1\ntimeline:\n  - {at_s: 0.1, at_s: 0.2, mode: stand}\n",
       ":5: field 'timeline[0].at_s': expected each key once"},
      {head + "duration_s: 1\nexpect:\n  fell: false\n  fell: true\n",
       ":6: field 'expect.fell': expected each key once"},
      {head + "duration_s: 1\nexpect: {sim_time_s: {min: 0, min: 1}}\n",
       "field 'expect.sim_time_s.min': expected each key once"},
  };
  for (const Case& c : cases) {
    const std::string s = file("s.yaml", c.text);
    expectQuadarmRefuses({"check", s}, c.fragment);
    expectQuadarmRefuses({"run", s, "--metrics", path("m.json")}, c.fragment);
  }
}

TEST_F(BadInputTest, ASecondDocumentIsRefused) {
  const std::string s = file("s.yaml", std::string(kShort) + "---\nduration_s: 5\n");
  expectQuadarmRefuses({"run", s, "--metrics", path("m.json")},
                       "s.yaml:5: field '(document 2)': expected one YAML document, found 2 "
                       "documents");
}

TEST_F(BadInputTest, RatesAreWholeNumbers) {
  const std::string s = file("s.yaml", std::string(kShort) + "control_rate_hz: 500.0000001\n");
  expectQuadarmRefuses({"check", s},
                       "s.yaml:4: field 'control_rate_hz': expected a whole number in [10, "
                       "20000], found '500.0000001'");
  const std::string p = file("p.yaml", std::string(kShort) + "physics_rate_hz: 1000.5\n");
  expectQuadarmRefuses({"check", p}, "field 'physics_rate_hz': expected a whole number");
}

TEST_F(BadInputTest, FifosAreRefusedNotOpened) {
  // Opening a FIFO for reading blocks until a writer comes: each of these hung until killed.
  fifo("robot_fifo.xml");
  file("scene.xml", "<mujoco><include file=\"robot_fifo.xml\"/></mujoco>\n");
  const std::string s = file("s.yaml", "format_version: 1\nscene: scene.xml\nduration_s: 0.02\n");
  expectQuadarmRefuses({"check", s}, "scene.xml: <include> file '" + path("robot_fifo.xml") +
                                         "': expected a regular file, found a FIFO");
  expectQuadarmRefuses({"run", s, "--metrics", path("m.json")}, "found a FIFO");
  expectQuadarmRefuses(
      {"info", "--model", path("robot_fifo.xml")},
      "model file '" + path("robot_fifo.xml") + "': expected a regular file, found a FIFO");
  const std::string scenario_fifo = fifo("s_fifo.yaml");
  expectQuadarmRefuses({"run", scenario_fifo},
                       "s_fifo.yaml: expected a regular file (a YAML scenario), found a FIFO");
  const std::string t =
      file("t.yaml", "format_version: 1\nscene: robot_fifo.xml\nduration_s: 0.02\n");
  expectQuadarmRefuses({"check", t},
                       "field 'scene': expected a scene name (flat, slope20, "
                       "stairs10, ledge15) or an MJCF file, found 'robot_fifo.xml' (a FIFO");
  expectRefused(QUADARM_HQP_SOLVE, {path("robot_fifo.xml")},
                "expected a regular HQP problem file, found a special file");
}

TEST_F(BadInputTest, SpecialFilesAreNotOutputs) {
  const std::string s = file("s.yaml", kShort);
  // The final rename would have replaced the device node (as root) or the FIFO.
  expectQuadarmRefuses({"run", s, "--metrics", "/dev/null"},
                       "--metrics '/dev/null': expected a regular file or a new file name, found "
                       "a character device");
  expectQuadarmRefuses({"run", s, "--log", fifo("out_fifo")}, "found a FIFO");
  expectQuadarmRefuses({"run", s, "--metrics", dir_.string()}, "found a directory");
}

TEST_F(BadInputTest, DirectoriesAreNotInputs) {
  fs::create_directory(dir_ / "d.yaml");
  expectQuadarmRefuses({"check", path("d.yaml")},
                       "d.yaml: expected a regular file (a YAML scenario), found a directory");
  expectQuadarmRefuses({"info", "--model", dir_.string()}, "found a directory");
  expectRefused(QUADARM_HQP_SOLVE, {dir_.string()}, "found a directory");
}

TEST_F(BadInputTest, MujocoErrorsAreOneLine) {
  // MuJoCo reports this with its own line breaks; the element and line are kept, on one line.
  const std::string model =
      file("bad.xml", "<mujoco>\n<worldbody>\n<bodyy/>\n</worldbody>\n</mujoco>\n");
  expectQuadarmRefuses({"info", "--model", model}, "MuJoCo could not load the model: ");
  const std::string s = file("s.yaml", "format_version: 1\nscene: bad.xml\nduration_s: 0.02\n");
  expectQuadarmRefuses({"check", s}, "MuJoCo could not load the model: ");
}

// A problem file of `vars` variables, one level with `ineq` inequality rows (values irrelevant:
// the sizes are refused before any row is read).
std::string hqpProblem(long vars, int ineq) {
  std::ostringstream out;
  out << "quadarm-hqp 1\nvars " << vars << "\nlevels 1\nlevel \"l\" eq 0 ineq " << ineq << "\n";
  for (int i = 0; i < ineq; ++i) {
    out << "ineq \"\" 1";
    for (long j = 0; j < vars; ++j) out << (j == i ? " 1" : " 0");
    out << "\n";
  }
  out << "end\n";
  return out.str();
}

TEST_F(BadInputTest, HqpSizesOverTheMaximaAreRefusedBeforeAllocating) {
  for (const long vars : {10000L, 1000000L, 100000000L, 1000000000L}) {
    const std::string p = file("big.hqp", hqpProblem(vars, 0));
    expectRefused(QUADARM_HQP_SOLVE, {p},
                  "big.hqp:2: expected the number of variables of at most 256, the maximum of "
                  "docs/hqp.md, found '" +
                      std::to_string(vars) + "'");
  }
  // A valid problem whose solver setup exhausted 4 GB (one QR object per null-space size).
  const std::string valid = file("valid1000.hqp", hqpProblem(1000, 333));
  expectRefused(QUADARM_HQP_SOLVE, {valid}, "expected the number of variables of at most 256");
  const std::string levels = file("levels.hqp", "quadarm-hqp 1\nvars 2\nlevels 1000000000\n");
  expectRefused(QUADARM_HQP_SOLVE, {levels}, "expected the number of levels of at most 16");
  // The second level may only have what the first left of the total.
  std::string text = "quadarm-hqp 1\nvars 1\nlevels 2\nlevel \"a\" eq 0 ineq 2000\n";
  for (int i = 0; i < 2000; ++i) text += "ineq \"\" 1 1\n";
  text += "level \"b\" eq 0 ineq 49\n";
  expectRefused(QUADARM_HQP_SOLVE, {file("rows2.hqp", text)},
                "rows2.hqp:2005: expected a number of inequality rows of at most 48 (2048 over "
                "all levels), the maximum of docs/hqp.md, found '49'");
}

}  // namespace
