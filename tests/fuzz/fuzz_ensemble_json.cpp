// libFuzzer harness of an ensemble directory's JSON as aggregate reads it
// (protocol/ensemble.hpp): the input is sample-0's prepare.json and summary.json beside a
// valid one-level cycle.csv; refused with an InputError or aggregated, never a crash or
// another exception.
#include <cstdint>
#include <fstream>

#include "directory_fuzz.hpp"
#include "model/errors.hpp"
#include "protocol/cycle_run.hpp"
#include "protocol/ensemble.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace granpack;
  const auto sample = fuzz::scratch_dir() / "sample-0";
  static const bool table_written = [&] {
    std::ofstream csv(sample / "cycle.csv");
    std::string header, row = "0,up,10000";
    for (const auto& c : cycle_columns()) header += (header.empty() ? "" : ",") + c;
    for (std::size_t k = 3; k < cycle_columns().size(); ++k) row += ",1";
    csv << header << "\n" << row << "\n";
    return true;
  }();
  (void)table_written;
  fuzz::write_bytes(sample / "prepare.json", data, size);
  fuzz::write_bytes(sample / "summary.json", data, size);
  try {
    aggregate_ensemble(fuzz::scratch_dir().string());
  } catch (const InputError&) {
  }
  return 0;
}
