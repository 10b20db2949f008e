#pragma once
// ParaView output: VTK XML UnstructuredGrid files (.vtu, ASCII), written atomically.
//   PATH                 the grains: one point (and one vertex cell) per grain, with point
//                        arrays radius (m), velocity (3, m/s), coordination (force-carrying
//                        contacts), rattler (1: not in the backbone), net_force |F| (N)
//   STEM-contacts.vtu    the contact network: one line cell per touching pair, from the
//                        centre of i to the centre of j's image nearest to it (2 points a
//                        contact), with cell arrays i, j, N (N), T (|T|, N), mobilization
//                        |T|/(mu N) (0 where mu N = 0) and sliding (1 at the Coulomb limit)
// A .pvd collection lists such files with a time value each (ParaView's time slider).
// docs/state-format.md describes the files.
#include <string>
#include <utility>
#include <vector>

#include "model/packing.hpp"

namespace granpack {

// True when `path` ends in .vtu (any case).
bool is_vtu_path(const std::string& path);

// STEM-contacts.vtu for PATH = STEM.vtu.
std::string contacts_vtu_path(const std::string& path);

// Writes the grains to `path` and the contacts to contacts_vtu_path(path). Throws
// InputError "cannot write PATH: reason" (io/state_io.hpp, write_text_atomic).
void write_vtu(const Packing& packing, const std::string& path);

// A ParaView collection: each (time, file) a DataSet, the file named relative to the
// collection's directory; `part` 0 for the grains, 1 for the contacts.
struct PvdEntry {
  double time = 0.0;
  int part = 0;
  std::string file;
};
void write_pvd(const std::vector<PvdEntry>& entries, const std::string& path);

}  // namespace granpack
