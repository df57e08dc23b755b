// `sipdem study` through the program: bad options are refused with exit code 2 before
// anything is written, and a study killed or run again keeps its finished cases and
// runs the ones that did not finish.
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

extern char** environ;

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int status = -1;
  std::string out, err;
};

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(SIPDEM_STUDY_TEST_DIR) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

// Runs `sipdem study <args>`, capturing both streams next to `dir`.
Outcome study(const fs::path& dir, const std::string& args) {
  const std::string log = dir.string() + ".out", err = dir.string() + ".err";
  const std::string cmd = "timeout 300 '" + std::string(SIPDEM_BINARY) + "' study " + args + " --out '" +
                          dir.string() + "' >'" + log + "' 2>'" + err + "'";
  const int raw = std::system(cmd.c_str());
  Outcome o;
  if (raw != -1 && WIFEXITED(raw)) o.status = WEXITSTATUS(raw);
  o.out = read_text(log);
  o.err = read_text(err);
  return o;
}

struct BadOption {
  std::string args, expected;  // expected: part of the error message
};

void PrintTo(const BadOption& b, std::ostream* os) { *os << b.args; }

class StudyBadOption : public testing::TestWithParam<BadOption> {};

TEST_P(StudyBadOption, IsRefusedWithExitCode2AndWritesNothing) {
  // A directory per case: CTest runs the cases in parallel.
  const std::string name = testing::UnitTest::GetInstance()->current_test_info()->name();
  const fs::path dir = scratch("bad_option_" + name.substr(name.rfind('/') + 1));
  const Outcome o = study(dir, GetParam().args);
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_NE(o.err.find(GetParam().expected), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir));
}

INSTANTIATE_TEST_SUITE_P(
    Options, StudyBadOption,
    testing::Values(BadOption{"roundness --preset fastest", "--preset: \"fastest\" is not a preset"},
                    BadOption{"roundness --preset quick --shapes ''", "--shapes: the list is empty"},
                    BadOption{"roundness --preset quick --shapes hexagon,blob", "\"blob\" is not a shape"},
                    BadOption{"roundness --preset quick --shapes square,rectangle:0.5",
                              "--shapes: \"rectangle:0.5\" is not a shape"},
                    BadOption{"roundness --preset quick --shapes /nonexistent/grain.csv",
                              "--shapes: the cases of shape grain do not load"},
                    BadOption{"roundness --preset quick --shapes rectangle:40",
                              "--shapes: the cases of shape rectangle:40 do not load"},
                    BadOption{"roundness --preset quick --angles 95", "--angles: 95"},
                    BadOption{"roundness --preset quick --set particles.count=10", "use --count"},
                    BadOption{"roundness --preset quick --set contact.friction=-1", "contact.friction"},
                    BadOption{"beverloo --preset quick --model soft", "--model: \"soft\""},
                    BadOption{"roundness --study /nonexistent/study.toml", "--study /nonexistent/study.toml"},
                    BadOption{"fidelity --preset quick --model rigid",
                              "--model: the fidelity study sets subspheres.model in each configuration"},
                    BadOption{"fidelity --preset quick --configurations paper,smooth",
                              "--configurations: \"smooth\" is not a configuration; expected one or more of "
                              "paper,paper-rigid,fair,spheropolygon"},
                    BadOption{"clogging --preset quick --avalanches 0", "--avalanches: 0; expected at least 1"},
                    BadOption{"clogging --preset quick --angles 70",
                              "--angles: the clogging study runs the flat-bottomed silo"},
                    BadOption{"clogging --preset quick --set clogging.avalanches=5", "use --avalanches"},
                    BadOption{"clogging --preset quick --orifices 0", "--orifices: 0 is not an orifice width"},
                    BadOption{"fidelity --preset quick --set 'contact.damping=\"per_host_pair\"'",
                              "the study sets contact.damping for every case; use --configurations instead"},
                    BadOption{"profiles --preset quick --end-time 0",
                              "--end-time: 0; expected the simulated seconds of each case, > 0"},
                    BadOption{"profiles --preset quick --end-time=-1", "--end-time: -1; expected"},
                    BadOption{"profiles --preset quick --end-time abc", "Could not convert: --end-time = abc"},
                    BadOption{"profiles --preset quick --angles 0,70",
                              "--angles: the profiles study runs the flat-bottomed silo"},
                    BadOption{"profiles --preset quick --set simulation.end_time=3.0", "use --end-time"},
                    BadOption{"profiles --preset quick --orifices 0.02,0.02", "--orifices: a width is listed twice"},
                    BadOption{"profiles --preset quick --avalanches 3", "not expected: 3 --avalanches"},
                    BadOption{"beverloo --preset quick --end-time 2", "not expected: 2 --end-time"},
                    BadOption{"beverloo --preset quick --angles=-10",
                              "--angles: -10 is not a base angle; expected degrees in [0, 90) (0: the flat-bottomed "
                              "silo)"},
                    BadOption{"beverloo --preset quick --angles 0,0", "--angles: an angle is listed twice"}),
    [](const testing::TestParamInfo<BadOption>& i) { return "case" + std::to_string(i.index); });

fs::file_time_type mtime(const fs::path& p) { return fs::last_write_time(p); }

bool complete(const fs::path& summary) {
  const auto j = nlohmann::json::parse(read_text(summary), nullptr, false);
  return !j.is_discarded() && j.contains("counts") && j["counts"]["in_bed"] == 0;
}

// A killed study leaves finished cases (complete summary.json) and at most one case
// without summary.json (run writes it last). Simulated here by removing one.
TEST(StudyResume, FinishedCasesAreKeptAndTheRestRun) {
  const fs::path dir = scratch("resume");
  const std::string args = "roundness --preset quick --shapes square,circle --angles 70 --repeats 1 --count 80 "
                           "--jobs 2 --no-plots";
  const Outcome first = study(dir, args);
  ASSERT_EQ(first.status, 0) << first.err;
  const fs::path kept = dir / "cases/square_a70_s1/summary.json", killed = dir / "cases/circle_a70_s1/summary.json";
  ASSERT_TRUE(complete(kept));
  ASSERT_TRUE(complete(killed));
  const auto kept_time = mtime(kept);
  fs::remove(killed);

  const Outcome second = study(dir, args);
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_NE(second.out.find("1 already finished, 1 to run"), std::string::npos) << second.out;
  EXPECT_EQ(mtime(kept), kept_time);  // not rerun
  EXPECT_TRUE(complete(killed));      // rerun from a fresh directory
  EXPECT_EQ(std::count_if(fs::directory_iterator(dir / "cases"), fs::directory_iterator(), [](auto&) { return true; }),
            2);
  const std::string csv = read_text(dir / "summary.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);  // header and one row per shape

  // The same directory with other settings is refused: its finished cases would not match.
  const Outcome other = study(dir, "roundness --preset quick --shapes square,circle --angles 70 --repeats 1 "
                                   "--count 90 --no-plots");
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("holds a study with other settings"), std::string::npos) << other.err;
  EXPECT_EQ(mtime(kept), kept_time);
}

// A study stopped by SIGTERM after its first case finished stops the running case too,
// exits 143, and run again keeps the finished case and runs the others.
TEST(StudyResume, KilledAfterTheFirstCaseResumesWithTheRest) {
  const fs::path dir = scratch("killed");
  const std::string args = "roundness --preset quick --shapes circle,square,triangle --angles 70 --repeats 1 "
                           "--count 80 --jobs 1 --no-plots";
  const std::string cmd = "exec '" + std::string(SIPDEM_BINARY) + "' study " + args + " --out '" + dir.string() +
                          "' >'" + dir.string() + ".killed.out' 2>&1";
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  const fs::path first = dir / "cases/circle_a70_s1/summary.json";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(first) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(first));
  kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << read_text(dir.string() + ".killed.out");
  ASSERT_TRUE(complete(first));
  EXPECT_FALSE(fs::exists(dir / "cases/triangle_a70_s1"));  // never started
  const auto first_time = mtime(first);

  const Outcome again = study(dir, args);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.out.find("1 already finished, 2 to run"), std::string::npos) << again.out;
  EXPECT_EQ(mtime(first), first_time);
  EXPECT_TRUE(complete(dir / "cases/square_a70_s1/summary.json"));
  EXPECT_TRUE(complete(dir / "cases/triangle_a70_s1/summary.json"));
}

// An outline that crosses itself (a bow tie) is refused with its file and line.
TEST(StudyShapes, AnInvalidVerticesFileIsRefusedWithItsLine) {
  const fs::path dir = scratch("bad_outline"), file = dir.string() + ".csv";
  std::ofstream(file) << "# a bow tie\n0,0\n1,0\n0,1\n1,1\n";
  const Outcome o = study(dir, "roundness --preset quick --shapes circle,'" + file.string() + "'");
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_NE(o.err.find(file.string() + ":"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("particles.vertices_file"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("--shapes: the cases of shape bad_outline do not load"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir));
}

// A rod and an outline given by a relative path run as a study; study.toml holds the
// outline's absolute path, so the study reruns from its file alone, keeping its cases.
TEST(StudyShapes, ARodAndAnOutlineRunAndRerunFromTheStudyFile) {
  const fs::path dir = scratch("rod_outline");
  const fs::path grain = fs::relative(fs::path(SIPDEM_EXAMPLES_DIR) / "grain.csv");
  const Outcome first = study(dir, "roundness --preset quick --shapes rectangle:3,'" + grain.string() +
                                       "' --angles 70 --repeats 1 --count 40 --set simulation.end_time=1.0 --no-plots");
  ASSERT_EQ(first.status, 0) << first.err;
  ASSERT_TRUE(complete(dir / "cases/rectangle:3_a70_s1/summary.json"));
  ASSERT_TRUE(complete(dir / "cases/grain_a70_s1/summary.json"));
  const std::string plan = read_text(dir / "study.toml");
  EXPECT_NE(plan.find("'" + fs::absolute(grain).lexically_normal().string() + "'"), std::string::npos) << plan;

  // No number of sides; the roundness 4 pi A / P^2 of a 3:1 rectangle is 12 pi / 64.
  std::istringstream csv(read_text(dir / "summary.csv"));
  std::string header, rod, outline;
  std::getline(csv, header);
  std::getline(csv, rod);
  std::getline(csv, outline);
  EXPECT_EQ(rod.rfind("rectangle:3,,", 0), 0u) << rod;
  EXPECT_NEAR(std::stod(rod.substr(std::string("rectangle:3,,").size())), 12.0 * M_PI / 64.0, 1e-6) << rod;
  EXPECT_EQ(outline.rfind("grain,,", 0), 0u) << outline;

  const auto kept = mtime(dir / "cases/grain_a70_s1/summary.json");
  const fs::path copy = dir.string() + ".study.toml";
  fs::copy_file(dir / "study.toml", copy, fs::copy_options::overwrite_existing);
  const Outcome again = study(dir, "roundness --study '" + copy.string() + "' --no-plots");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.out.find("2 already finished, 0 to run"), std::string::npos) << again.out;
  EXPECT_EQ(mtime(dir / "cases/grain_a70_s1/summary.json"), kept);
}

}  // namespace
