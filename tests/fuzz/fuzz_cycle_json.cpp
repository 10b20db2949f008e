// libFuzzer harness of a cycle directory's summary.json as a resumed run reads it
// (protocol/cycle_run.hpp, resume_summary): refused with an InputError or accepted,
// never a crash or another exception.
#include <cstdint>

#include "directory_fuzz.hpp"
#include "model/errors.hpp"
#include "protocol/cycle_run.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace granpack;
  static const CycleOptions options;
  static const nlohmann::json params = cycle_parameters(options, 1e4, "0123456789abcdef");
  const auto path = fuzz::scratch_dir() / "summary.json";
  fuzz::write_bytes(path, data, size);
  try {
    resume_summary(path.string(), params, options);
  } catch (const InputError&) {
  }
  return 0;
}
