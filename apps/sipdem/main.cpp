// sipdem: the command-line program. Thin: parses arguments, calls the library, writes
// the result files, and maps failures to exit codes (0 ok, 1 runtime failure, 2 bad input).
// Each subcommand lives in its own cmd_*.cpp.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "commands.hpp"

int main(int argc, char** argv) {
  using namespace sipdem::cli;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // keep our lines in order with the progress on stderr
  CLI::App app{"sipdem: discrete element simulation of 2D polygon and disc flows (SIPHPM)", "sipdem"};
  app.require_subcommand(1);
  int rc = exit_ok;
  add_run_command(app, rc);
  add_check_command(app, rc);
  add_shape_command(app, rc);
  add_bench_command(app, rc);
  add_render_command(app, rc);
  add_study_command(app, rc);
  add_probe_command(app, rc);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? exit_ok : exit_bad_input;
  }
  return rc;
}
