#pragma once
// Checkpoint files in an output directory: checkpoint_<step>.sdck, written durably
// (temporary file, fsync, rename, fsync of the directory), the last two kept.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sipdem/io/checkpoint.hpp"

namespace sipdem {

// How many checkpoints stay on disk: the newest, and one before it in case the newest
// was cut short by a crash of the machine after the rename.
inline constexpr int checkpoints_kept = 2;

// Writes `bytes` as the checkpoint of step `step` in dir and removes all but the newest
// checkpoints_kept. Returns the path. Throws OutputError naming the path on failure.
std::string save_checkpoint(const std::string& dir, int64_t step, const std::string& bytes);

// The checkpoint files in dir, newest first (empty if none, or no such directory).
std::vector<std::string> list_checkpoints(const std::string& dir);

// Reads a whole file; throws OutputError naming the path on failure.
std::string read_file_bytes(const std::string& path);

// Flushes a file's data to the disk (fsync); throws OutputError naming the path.
void sync_file(const std::string& path);

// The newest checkpoint in dir that decodes for this case. A file that does not (corrupt,
// truncated, another version or case) is passed over with its reason in `refused`;
// nullopt when none is usable.
std::optional<Checkpoint> newest_valid_checkpoint(const std::string& dir, uint64_t fingerprint,
                                                  std::vector<std::string>& refused, std::string& path);

// Whether the output files in dir hold at least what checkpoint `cp` (read from cp_path)
// recorded of them: "" if so, else which one does not, e.g. "DIR/series.csv is shorter
// than the 1234 bytes recorded in DIR/checkpoint_00000100.sdck".
std::string outputs_short_of(const std::string& dir, const Checkpoint& cp, const std::string& cp_path);

}  // namespace sipdem
