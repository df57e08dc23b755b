// sipdem render DIR: re-renders DIR/snapshots/*.png from the frames of a run
// (DIR/frames/*.vtp and DIR/walls.vtp, read back from our own VTK files), and with
// --movie assembles DIR/movie.mp4 (H.264) and DIR/movie.gif with ffmpeg.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "sipdem/io/frame_output.hpp"
#include "sipdem/io/output_files.hpp"

namespace sipdem::cli {

namespace {

// Runs a program with its arguments (no shell, so paths need no quoting); returns its
// exit status, 127 if it could not be started.
int run_program(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return 127;
  if (pid == 0) {
    execvp(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

// Encodes the snapshots into `out` through a temporary file renamed into place.
bool encode(const std::string& dir, int fps, const std::string& out, const std::vector<std::string>& codec) {
  const std::string tmp = out + ".tmp";
  std::vector<std::string> args = {"ffmpeg", "-y", "-loglevel", "error", "-framerate", std::to_string(fps),
                                   "-pattern_type", "glob", "-i", dir + "/snapshots/*.png"};
  args.insert(args.end(), codec.begin(), codec.end());
  args.push_back(tmp);
  const int rc = run_program(args);
  if (rc != 0) {
    fmt::print(stderr, "error: ffmpeg failed (status {}{}) writing {}\n", rc,
               rc == 127 ? ": is ffmpeg installed? run scripts/install-deps.sh" : "", out);
    std::filesystem::remove(tmp);
    return false;
  }
  std::filesystem::rename(tmp, out);
  return true;
}

int render(const std::string& dir, const std::string& colour, bool movie, int fps) {
  int n = 0;
  try {
    n = render_snapshots(dir, colouring_named(colour));
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n(render reads DIR/walls.vtp and DIR/frames/*.vtp written by `sipdem run` with "
                       "output.frame_interval > 0)\n", e.what());
    return exit_bad_input;
  }
  if (n == 0) {
    fmt::print(stderr, "error: {}/frames holds no .vtp frames; run with output.frame_interval > 0\n", dir);
    return exit_bad_input;
  }
  fmt::print("rendered {} snapshots coloured by {} into {}/snapshots\n", n, colour, dir);
  if (!movie) return exit_ok;
  // H.264 in yuv420p plays everywhere; the snapshots have even sizes for it. The GIF is
  // half width, with a palette made from the frames themselves.
  if (!encode(dir, fps, dir + "/movie.mp4", {"-c:v", "libx264", "-pix_fmt", "yuv420p", "-f", "mp4"}) ||
      !encode(dir, fps, dir + "/movie.gif",
              {"-vf", "scale=iw/2:-1:flags=lanczos,split[a][b];[a]palettegen[p];[b][p]paletteuse", "-f", "gif"}))
    return exit_runtime;
  fmt::print("movie: {}/movie.mp4, {}/movie.gif ({} frames at {} fps)\n", dir, dir, n, fps);
  return exit_ok;
}

}  // namespace

void add_render_command(CLI::App& app, int& rc) {
  struct Options {
    std::string dir, colour = "layer";
    bool movie = false;
    int fps = 10;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("render", "re-render the snapshots of a run from its frames, optionally as a movie");
  cmd->add_option("dir", o->dir, "output directory of a run")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--colour", o->colour, "fill by initial height layer, by speed or by species (mixtures)")
      ->check(CLI::IsMember({"layer", "speed", "species"}));
  cmd->add_flag("--movie", o->movie, "also write movie.mp4 and movie.gif (ffmpeg)");
  cmd->add_option("--fps", o->fps, "frames per second of the movie")->check(CLI::PositiveNumber);
  cmd->callback([o, &rc] { rc = render(o->dir, o->colour, o->movie, o->fps); });
}

}  // namespace sipdem::cli
