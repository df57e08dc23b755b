#pragma once
// Checkpoints: the complete state of a run between two steps (RunState) in a
// versioned binary file, so that a resumed run continues bit for bit.
//
// Layout (all integers little-endian):
//   8 bytes  magic "SIPDEMCK"
//   u32      format version (checkpoint_format_version)
//   u64      fingerprint of the resolved case (case_fingerprint): a checkpoint of
//            another case is refused
//   u64      payload size in bytes
//   payload  every field of RunState, one by one (checkpoint.cpp), then the sizes
//            of the output files at the checkpoint
//   u32      CRC-32 of everything before it
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "sipdem/io/byte_codec.hpp"
#include "sipdem/scenario/hopper_case.hpp"
#include "sipdem/scenario/run.hpp"

namespace sipdem {

// Bump on any change of the payload (a new field of RunState included).
inline constexpr uint32_t checkpoint_format_version = 17;

// A checkpoint file is its header (the SIPDEMCK mark, the format version, the case
// fingerprint and the payload's length), the payload, and a CRC-32 of all before it.
inline constexpr size_t checkpoint_header_size = 8 + 4 + 8 + 8;
inline constexpr size_t checkpoint_checksum_size = 4;

// How long an output file was when the checkpoint was written, so a resumed run can cut
// it back to that point and append from there.
struct OutputMark {
  std::string name;  // file name inside the output directory, e.g. "series.csv"
  uint64_t bytes = 0;
};

struct Checkpoint {
  uint64_t case_fingerprint = 0;
  RunState state;
  std::vector<OutputMark> outputs;
};

// A fingerprint of everything in the resolved case that shapes the trajectory and the
// result files. Left out: output.dir, simulation.threads (results do not depend on the
// thread count) and the checkpoint intervals, which may change between the runs.
uint64_t case_fingerprint(const ResolvedCase& c);

// The file bytes of a checkpoint of `state`, with the output files' lengths.
std::string encode_checkpoint(uint64_t case_fingerprint, const RunState& state,
                              const std::vector<OutputMark>& outputs);

// Decodes a checkpoint file's bytes. Throws DecodeError saying what is wrong: not a
// checkpoint, another format version, truncated, checksum mismatch, another case
// (fingerprint differs from `expected_fingerprint`), or an inconsistent state.
Checkpoint decode_checkpoint(std::string_view bytes, uint64_t expected_fingerprint);

// The payload alone (no header, no checksum): what decode_checkpoint reads once the
// frame is verified. Exposed for the fuzzer, which would otherwise stop at the checksum.
Checkpoint decode_checkpoint_payload(std::string_view payload);

}  // namespace sipdem
