// Reliability of `sipdem run`, as a user meets it: a run killed at about 60 % resumes
// from its checkpoint to the very same bytes as a run never interrupted; SIGTERM and
// SIGINT leave a checkpoint and exit 143 and 130; damaged or foreign checkpoints are
// refused with exit 2; an occupied output directory is refused unless --force; a
// provoked blow-up stops with exit 1 and names the host.
//
// The uninterrupted reference is the CTest fixture `reliability` (tests/CMakeLists.txt):
// small_hopper.toml, one thread, checkpoints every 0.05 s, written to
// SIPDEM_RELIABILITY_DIR/reference.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

const fs::path base = SIPDEM_RELIABILITY_DIR;
const std::string case_path = std::string(SIPDEM_EXAMPLES_DIR) + "/small_hopper.toml";
const std::vector<std::string> run_args = {"--threads", "1", "--set", "output.frame_interval=0",
                                           "--set", "output.checkpoint_interval=0.05"};

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

size_t line_count(const fs::path& p) {
  const std::string s = read_text(p);
  return static_cast<size_t>(std::count(s.begin(), s.end(), '\n'));
}

std::vector<fs::path> checkpoints(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".sdck") out.push_back(it->path());
  std::sort(out.begin(), out.end());
  return out;
}

// Starts `sipdem run CASE --out dir <run_args> <extra>` with stdout and stderr in dir.log.
pid_t start(const fs::path& dir, const std::vector<std::string>& extra, const std::string& case_file = case_path) {
  std::vector<std::string> args = {SIPDEM_BINARY, "run", case_file, "--out", dir.string()};
  args.insert(args.end(), run_args.begin(), run_args.end());
  args.insert(args.end(), extra.begin(), extra.end());
  const std::string log = dir.string() + ".log";
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen(log.c_str(), "w", stdout) || dup2(fileno(stdout), 2) < 0) _exit(127);  // one file offset for both
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// The exit code, or 1000 + the signal that ended the process.
int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
}

int run(const fs::path& dir, const std::vector<std::string>& extra = {}, const std::string& case_file = case_path) {
  return wait_for(start(dir, extra, case_file));
}

std::string log_of(const fs::path& dir) { return read_text(dir.string() + ".log"); }

// Waits until `ready` holds (polling every 10 ms), then sends `sig`.
template <class F>
void signal_when(pid_t pid, int sig, F&& ready) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!ready() && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  kill(pid, sig);
}

fs::path fresh(const std::string& name) {
  const fs::path dir = base / name;
  fs::remove_all(dir);
  return dir;
}

// summary.json without what differs between any two runs: timings and the directory.
nlohmann::json comparable_summary(const fs::path& dir) {
  nlohmann::json j = nlohmann::json::parse(read_text(dir / "summary.json"));
  j.erase("performance");
  j.erase("wall_seconds");
  j["inputs"]["output"].erase("dir");
  return j;
}

void expect_same_results(const fs::path& dir, const fs::path& ref = base / "reference") {
  EXPECT_EQ(read_text(dir / "discharge.csv"), read_text(ref / "discharge.csv"));
  EXPECT_EQ(read_text(dir / "series.csv"), read_text(ref / "series.csv"));
  EXPECT_EQ(comparable_summary(dir), comparable_summary(ref));
}

TEST(KillAndResume, SigkillAtSixtyPercentResumesToTheSameBytes) {
  const fs::path dir = fresh("sigkill");
  const pid_t pid = start(dir, {});
  // 60 % of the 300 grains discharged: the header, the 0 row and 180 exits.
  signal_when(pid, SIGKILL, [&] { return line_count(dir / "discharge.csv") >= 182 && !checkpoints(dir).empty(); });
  ASSERT_EQ(wait_for(pid), 1000 + SIGKILL);
  ASSERT_FALSE(fs::exists(dir / "summary.json")) << "the run finished before the kill";
  EXPECT_LE(checkpoints(dir).size(), 2u);  // the last two are kept
  ASSERT_EQ(run(dir, {"--resume"}), 0) << log_of(dir);
  EXPECT_NE(log_of(dir).find("resuming from"), std::string::npos);
  expect_same_results(dir);
}

// `case_file` run with `args`, killed once discharge.csv has `kill_at` lines (and a
// checkpoint is on disk) and resumed: it ends in the bytes of the run never interrupted.
void kill_and_resume(const std::string& name, const std::string& case_file, const std::vector<std::string>& args,
                     size_t kill_at) {
  const fs::path ref = fresh(name + "_reference"), dir = fresh(name + "_sigkill");
  ASSERT_EQ(run(ref, args, case_file), 0) << log_of(ref);
  ASSERT_GT(line_count(ref / "discharge.csv"), kill_at) << "the reference run ended before the kill point";
  const pid_t pid = start(dir, args, case_file);
  signal_when(pid, SIGKILL, [&] { return line_count(dir / "discharge.csv") >= kill_at && !checkpoints(dir).empty(); });
  ASSERT_EQ(wait_for(pid), 1000 + SIGKILL);
  ASSERT_FALSE(fs::exists(dir / "summary.json")) << "the run finished before the kill";
  std::vector<std::string> resume = args;
  resume.push_back("--resume");
  ASSERT_EQ(run(dir, resume, case_file), 0) << log_of(dir);
  EXPECT_NE(log_of(dir).find("resuming from"), std::string::npos);
  expect_same_results(dir, ref);
}

// With hopper.refill, 80 grains killed after 120 exits, more than the bed holds (the
// reinsertions under way; the header and the 0 row besides).
void expect_refilled_run_resumes(const std::string& name, const std::string& case_file,
                                 std::vector<std::string> refill) {
  refill.insert(refill.end(), {"--set", "particles.count=80", "--set", "hopper.width=0.06", "--set",
                               "hopper.orifice=0.02", "--set", "hopper.refill=true", "--set", "simulation.end_time=0.8"});
  kill_and_resume(name, case_file, refill, 122);
}

TEST(KillAndResume, RefilledRunResumesToTheSameBytes) { expect_refilled_run_resumes("refill", case_path, {}); }

// The same with the bidisperse discs (a flat-bottomed silo, so that the bed of 80 stays
// above the floor): each particle waiting to be put back keeps its species and size.
TEST(KillAndResume, RefilledMixtureResumesToTheSameBytes) {
  expect_refilled_run_resumes("refill_mixture", std::string(SIPDEM_EXAMPLES_DIR) + "/hopper_bidisperse.toml",
                              {"--set", "hopper.base_angle=0", "--set", "output.frame_interval=0"});
}

// An example case of 200 grains, killed at about 60 % (122 lines of discharge.csv).
void kill_example_and_resume(const std::string& example, const std::vector<std::string>& args,
                             const std::string& name) {
  kill_and_resume(name, std::string(SIPDEM_EXAMPLES_DIR) + "/" + example, args, 122);
}

// The circle-hexagon mixture of the examples: species columns, mixing index and per-species
// summary included, so the checkpoint holds each host's shape.
TEST(KillAndResume, MixtureResumesToTheSameBytes) {
  kill_example_and_resume("hopper_circle_hexagon.toml", {"--set", "particles.count=200", "--set", "output.frame_interval=0"},
                  "mixture");
  EXPECT_NE(read_text(base / "mixture_sigkill" / "series.csv").find(",mixing_index\n"), std::string::npos);
}

// Concave crosses under the spheropolygon representation: the piece-pair springs are in the
// checkpoint.
TEST(KillAndResume, ConcaveSpheropolygonsResumeToTheSameBytes) {
  kill_example_and_resume("hopper_cross.toml",
                  {"--set", "particles.count=200", "--set", "output.frame_interval=0", "--set",
                   "particles.representation=spheropolygon", "--set", "output.checkpoint_interval=0.05"},
                  "cross_spheropolygon");
}

TEST(Signals, SigtermWritesACheckpointThatResumes) {
  const fs::path dir = fresh("sigterm");
  const pid_t pid = start(dir, {});
  signal_when(pid, SIGTERM, [&] { return line_count(dir / "discharge.csv") >= 60; });
  ASSERT_EQ(wait_for(pid), 143) << log_of(dir);
  EXPECT_NE(log_of(dir).find("stopped by signal 15"), std::string::npos) << log_of(dir);
  ASSERT_FALSE(checkpoints(dir).empty());
  ASSERT_EQ(run(dir, {"--resume"}), 0) << log_of(dir);
  expect_same_results(dir);
}

TEST(Signals, SigintExits130WithACheckpoint) {
  const fs::path dir = fresh("sigint");
  const pid_t pid = start(dir, {});
  signal_when(pid, SIGINT, [&] { return line_count(dir / "series.csv") >= 5; });
  ASSERT_EQ(wait_for(pid), 130) << log_of(dir);
  EXPECT_EQ(checkpoints(dir).size(), 1u);
  EXPECT_NE(log_of(dir).find("--resume"), std::string::npos) << log_of(dir);
}

// A copy of the reference's outputs and checkpoints, with `damage` applied to the
// checkpoints chosen by `which` (all, or only the newest).
fs::path damaged_copy(const std::string& name, bool only_newest, void (*damage)(const fs::path&)) {
  const fs::path dir = fresh(name);
  fs::create_directories(dir);
  for (const char* f : {"series.csv", "discharge.csv"}) fs::copy_file(base / "reference" / f, dir / f);
  std::vector<fs::path> cps = checkpoints(base / "reference");
  EXPECT_EQ(cps.size(), 2u);
  for (const fs::path& p : cps) fs::copy_file(p, dir / p.filename());
  cps = checkpoints(dir);
  for (size_t i = only_newest ? cps.size() - 1 : 0; i < cps.size(); ++i) damage(cps[i]);
  return dir;
}

void flip_a_byte(const fs::path& p) {
  std::string s = read_text(p);
  s[s.size() / 2] = static_cast<char>(s[s.size() / 2] ^ 0x01);
  std::ofstream(p, std::ios::binary) << s;
}
void truncate(const fs::path& p) { fs::resize_file(p, fs::file_size(p) * 2 / 3); }
void future_version(const fs::path& p) {
  std::string s = read_text(p);
  s[8] = static_cast<char>(s[8] + 1);
  std::ofstream(p, std::ios::binary) << s;
}

TEST(CorruptCheckpoint, FlippedByteIsRefused) {
  const fs::path dir = damaged_copy("flipped", false, flip_a_byte);
  EXPECT_EQ(run(dir, {"--resume"}), 2);
  EXPECT_NE(log_of(dir).find("checksum mismatch"), std::string::npos) << log_of(dir);
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

TEST(CorruptCheckpoint, TruncatedIsRefused) {
  const fs::path dir = damaged_copy("truncated", false, truncate);
  EXPECT_EQ(run(dir, {"--resume"}), 2);
  EXPECT_NE(log_of(dir).find("truncated"), std::string::npos) << log_of(dir);
}

TEST(CorruptCheckpoint, OtherVersionIsRefused) {
  const fs::path dir = damaged_copy("version", false, future_version);
  EXPECT_EQ(run(dir, {"--resume"}), 2);
  EXPECT_NE(log_of(dir).find("but this sipdem reads version"), std::string::npos) << log_of(dir);
}

TEST(CorruptCheckpoint, OtherCaseIsRefused) {
  const fs::path dir = damaged_copy("other_case", false, [](const fs::path&) {});
  EXPECT_EQ(run(dir, {"--resume", "--set", "contact.friction=0.4"}), 2);
  EXPECT_NE(log_of(dir).find("another case"), std::string::npos) << log_of(dir);
}

// A damaged newest checkpoint is passed over for the one before it, with a warning,
// and the run still ends with the reference's bytes.
TEST(CorruptCheckpoint, FallsBackToThePreviousOne) {
  const fs::path dir = damaged_copy("fallback", true, flip_a_byte);
  ASSERT_EQ(run(dir, {"--resume"}), 0) << log_of(dir);
  EXPECT_NE(log_of(dir).find("passed over"), std::string::npos) << log_of(dir);
  expect_same_results(dir);
}

TEST(CorruptCheckpoint, NoCheckpointToResume) {
  const fs::path dir = fresh("nothing");
  EXPECT_EQ(run(dir, {"--resume"}), 2);
  EXPECT_NE(log_of(dir).find("no checkpoint"), std::string::npos) << log_of(dir);
}

TEST(OutputSafety, OccupiedDirectoryIsRefusedAndUntouched) {
  const fs::path dir = fresh("occupied");
  fs::create_directories(dir);
  std::ofstream(dir / "series.csv") << "an earlier run\n";
  std::ofstream(dir / "notes.txt") << "mine\n";
  const auto stamp = fs::last_write_time(dir / "series.csv");
  EXPECT_EQ(run(dir), 2);
  EXPECT_NE(log_of(dir).find("not empty"), std::string::npos) << log_of(dir);
  EXPECT_EQ(read_text(dir / "series.csv"), "an earlier run\n");
  EXPECT_EQ(fs::last_write_time(dir / "series.csv"), stamp);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);

  EXPECT_EQ(run(dir, {"--resume", "--force"}), 2);  // the two exclude each other

  ASSERT_EQ(run(dir, {"--force", "--set", "simulation.end_time=0.03"}), 0) << log_of(dir);
  EXPECT_EQ(read_text(dir / "series.csv").rfind("t,phase,", 0), 0u);
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_EQ(read_text(dir / "notes.txt"), "mine\n");  // not a file of a run: left alone
}

// dt at 0.97 of the stability limit with the explicit restoring integrator: the
// sub-sphere oscillators blow up within a hundred steps.
TEST(NumericalGuard, BlowUpStopsWithTheHostNamed) {
  const fs::path dir = fresh("blowup");
  EXPECT_EQ(run(dir, {"--set", "subspheres.model=siphpm", "--set", "subspheres.restoring_integrator=explicit", "--set",
                      "simulation.dt=3.0e-6"}),
            1);
  const std::string log = log_of(dir);
  EXPECT_NE(log.find("numerical failure: host "), std::string::npos) << log;
  EXPECT_NE(log.find("(step "), std::string::npos) << log;
  EXPECT_NE(log.find("likely causes"), std::string::npos) << log;
  EXPECT_EQ(read_text(dir / "series.csv").rfind("t,phase,", 0), 0u);  // the outputs so far stay readable
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

}  // namespace
