#pragma once
// Case files: TOML (toml++) -> validated HopperCase, with every error naming the file,
// line and key, what was expected and what to do. Nothing here writes files or exits.
#include <string>
#include <vector>

#include "sipdem/scenario/hopper_case.hpp"

namespace sipdem {

struct CaseError {
  std::string where;    // "case.toml:12" or "--set contact.friction=-1"
  std::string key;      // "contact.friction"
  std::string message;  // what was found, what was expected, what to do

  std::string text() const;  // one line: "<where>: <key>: <message>"
};

struct LoadedCase {
  HopperCase def;
  ResolvedCase resolved;       // valid only when errors is empty
  std::vector<CaseError> errors;
  bool ok() const { return errors.empty(); }
};

// Reads and validates a case file; `overrides` are "key.path=value" strings (--set).
LoadedCase load_case(const std::string& path, const std::vector<std::string>& overrides = {});

// The same from text (tests, and the loader above after reading the file).
LoadedCase parse_case(const std::string& text, const std::string& source_name,
                      const std::vector<std::string>& overrides = {});

// The resolved case as TOML with comments giving the reason for each derived value.
std::string describe_resolved(const ResolvedCase& r);

}  // namespace sipdem
