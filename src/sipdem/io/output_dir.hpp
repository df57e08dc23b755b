#pragma once
// The output directory of a run: what is in it already, and clearing a previous run's
// files for `run --force`.
#include <string>
#include <vector>

namespace sipdem {

// Names of the entries in dir, sorted; empty if dir does not exist. Throws OutputError
// if the path exists but is not a directory, or cannot be listed.
std::vector<std::string> output_dir_entries(const std::string& dir);

// Removes what a sipdem run writes into dir (summary.json, the CSV files, checkpoints,
// the frame files and folders) and nothing else, so a run started over leaves no
// stale file of the old one beside its own. Throws OutputError naming the path.
void remove_previous_outputs(const std::string& dir);

}  // namespace sipdem
