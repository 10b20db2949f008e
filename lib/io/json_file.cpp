#include "io/json_file.hpp"

#include <fstream>
#include <iterator>

#include "model/errors.hpp"

namespace granpack {

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot be read");
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxJsonFileBytes)
      throw InputError(path + ": larger than " + std::to_string(kMaxJsonFileBytes) +
                       " bytes: not a file granpack wrote");
  }
  if (in.bad()) throw InputError(path + ": read error");
  return parse_json_text(text, path);
}

nlohmann::json parse_json_text(const std::string& text, const std::string& name) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(name + ": not JSON (" + excerpt(e.what(), 200) + ")");
  }
}

}  // namespace granpack
