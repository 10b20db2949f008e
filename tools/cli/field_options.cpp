#include "field_options.hpp"

#include <cstdlib>

namespace granpack::cli {

CLI::Validator field_validator(const FieldInfo& field) {
  const FieldRange range = field.range;
  const std::string text = "(" + range.describe("x") + ")";
  return CLI::Validator(
      [range, text](std::string& v) {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (end == v.c_str() || *end != '\0') return "not a number: " + v;
        return range.contains(x) ? std::string() : "Value " + v + " not in range " + text;
      },
      text);
}

}  // namespace granpack::cli
