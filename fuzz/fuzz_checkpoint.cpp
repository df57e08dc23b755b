// libFuzzer target: the checkpoint reader. Any bytes must decode or be refused with a
// DecodeError; never a crash, a hang, an allocation beyond the input or a sanitizer
// report. The CRC stops nearly every mutation of a whole file, so the payload after a
// checkpoint's header is fed to the payload decoder as well; what it accepts
// must encode back to the very same bytes.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sipdem/io/checkpoint.hpp"

namespace {
constexpr size_t header = sipdem::checkpoint_header_size, checksum = sipdem::checkpoint_checksum_size;

void payload(std::string_view bytes) {
  try {
    const sipdem::Checkpoint cp = sipdem::decode_checkpoint_payload(bytes);
    const std::string again = sipdem::encode_checkpoint(0, cp.state, cp.outputs);
    if (again.substr(header, again.size() - header - checksum) != bytes) __builtin_trap();
  } catch (const sipdem::DecodeError&) {
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    (void)sipdem::decode_checkpoint(bytes, 0);
  } catch (const sipdem::DecodeError&) {
  }
  if (bytes.starts_with("SIPDEMCK") && bytes.size() >= header + checksum)
    payload(bytes.substr(header, bytes.size() - header - checksum));
  else
    payload(bytes);
  return 0;
}
