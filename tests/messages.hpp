#pragma once
// Whether any of a list of error messages mentions a phrase: the bad-input tests check
// that the message names the option or key at fault.
#include <string>
#include <vector>

namespace sipdem {

inline bool any_mentions(const std::vector<std::string>& messages, const std::string& what) {
  for (const std::string& m : messages)
    if (m.find(what) != std::string::npos) return true;
  return false;
}

}  // namespace sipdem
