#pragma once
// The JSON files granpack writes beside its runs (summary.json, prepare.json), read back
// with one error rule: a missing, oversized or unparsable file is an InputError naming
// the file.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

namespace granpack {

// Largest JSON file read: a summary.json of the longest cycle (kMaxCycleLevels levels) is
// under 100 kB, a prepare.json under 10 kB.
constexpr std::size_t kMaxJsonFileBytes = std::size_t{16} << 20;

// Throws InputError "PATH: cannot be read", "PATH: larger than N bytes" or "PATH: not
// JSON (parser message)".
nlohmann::json read_json_file(const std::string& path);

// `text` parsed; InputError "NAME: not JSON (parser message)" otherwise.
nlohmann::json parse_json_text(const std::string& text, const std::string& name);

}  // namespace granpack
