#include "option_checks.hpp"

#include <cmath>
#include <cstdlib>
#include <regex>
#include <string>

#include "model/errors.hpp"

namespace granpack::cli {
namespace {

// "" when `text` is a whole finite number, else what is wrong with it.
std::string finite_number_problem(const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  if (text.empty() || end == begin || *end != '\0') return text + " is not a number";
  if (!std::isfinite(value)) return text + " is not a finite number";
  return {};
}

// CLI11's range messages with their std::to_string bounds ("0.000000 to 1797...0.000000")
// rewritten with %g.
std::string with_short_numbers(const std::string& message) {
  static const std::regex decimal(R"(-?[0-9]+\.[0-9]+(e[-+]?[0-9]+)?)");
  std::string out;
  auto last = message.cbegin();
  for (std::sregex_iterator it(message.begin(), message.end(), decimal), end; it != end; ++it) {
    out.append(last, (*it)[0].first);
    out += format_number(std::strtod(it->str().c_str(), nullptr));
    last = (*it)[0].second;
  }
  out.append(last, message.cend());
  return out;
}

// Wraps validator `v` so that its refusal reads "VALUE must be > 0" (CLI::PositiveNumber),
// "VALUE must be >= 0" (CLI::NonNegativeNumber), or its own message with %g bounds.
void shorten_message(CLI::Validator& v) {
  const CLI::Validator original = v;
  const std::string name = v.get_description();  // CLI11 names its ranges by description
  v.operation([original, name](std::string& text) {
    const std::string message = original(text);
    if (message.empty()) return message;
    if (name == "POSITIVE") return text + " must be > 0";
    if (name == "NONNEGATIVE") return text + " must be >= 0";
    return with_short_numbers(message);
  });
}

void install_on_option(CLI::Option* option) {
  for (int k = 0;; ++k) {
    CLI::Validator* v = nullptr;
    try {
      v = option->get_validator(k);
    } catch (const CLI::OptionNotFound&) {
      break;
    }
    shorten_message(*v);
  }
  // Floating-point options (CLI11's type name FLOAT): finite numbers only, checked first
  // (transform() puts the check before the range validators).
  if (option->get_type_name().rfind("FLOAT", 0) == 0)
    option->transform(CLI::Validator(finite_number_problem, "", "finite"));
}

}  // namespace

void install_number_checks(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) install_on_option(option);
  for (CLI::App* sub : app.get_subcommands({})) install_number_checks(*sub);
}

}  // namespace granpack::cli
