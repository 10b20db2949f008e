#pragma once
// The JSON files granpack writes beside its runs (summary.json, prepare.json), read back
// with one error rule: a missing or unparsable file is an InputError naming the file.
#include <nlohmann/json.hpp>
#include <string>

namespace granpack {

// Throws InputError "PATH: cannot be read" or "PATH: not JSON (parser message)".
nlohmann::json read_json_file(const std::string& path);

}  // namespace granpack
