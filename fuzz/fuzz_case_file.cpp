// libFuzzer target: the case-file loader. Any text, with or without a --set override,
// must come back as a valid case or as errors; never a crash, a hang or a sanitizer
// report. A valid case is also described, the path `sipdem check` takes.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sipdem/io/case_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  // A line "#set a.b=v" at the very start is also applied as --set, so the fuzzer
  // reaches the override parser with the same input.
  std::vector<std::string> overrides;
  if (text.rfind("#set ", 0) == 0) overrides.push_back(text.substr(5, text.find('\n') - 5));
  const sipdem::LoadedCase c = sipdem::parse_case(text, "fuzz.toml", overrides);
  if (c.ok()) {
    const std::string described = sipdem::describe_resolved(c.resolved);
    if (described.empty()) __builtin_trap();
  } else {
    for (const sipdem::CaseError& e : c.errors)
      if (e.message.empty()) __builtin_trap();  // every refusal says why
  }
  return 0;
}
