#pragma once
// The subcommands of the sipdem program. Each file cmd_*.cpp registers one subcommand
// on the CLI11 app; its callback stores the exit code in `rc`.
#include <CLI/CLI.hpp>

#include "sipdem/io/case_file.hpp"

namespace sipdem::cli {

inline constexpr int exit_ok = 0, exit_runtime = 1, exit_bad_input = 2;

// Prints every error of a case that failed to load; returns exit_bad_input.
int report_errors(const LoadedCase& c);

void add_run_command(CLI::App& app, int& rc);
void add_check_command(CLI::App& app, int& rc);
void add_shape_command(CLI::App& app, int& rc);
void add_bench_command(CLI::App& app, int& rc);
void add_render_command(CLI::App& app, int& rc);
void add_study_command(CLI::App& app, int& rc);
void add_probe_command(CLI::App& app, int& rc);

}  // namespace sipdem::cli
