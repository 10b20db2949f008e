#pragma once
// What the LAMMPS data and dump readers share (lib/io internal, not a public API): atoms
// as LAMMPS lists them (by id, in any order, lab-frame velocities) turned into a Packing.
#include <string>
#include <vector>

#include "model/packing.hpp"

namespace granpack::detail {

struct LammpsAtom {
  long id = 0;
  long line = 0;           // where it was read, for messages
  double radius = 0.0;     // m
  double density = 0.0;    // kg/m^3; <= 0: not given
  Vec3 position = Vec3::Zero();  // m, lab frame (origin not yet subtracted)
  Vec3 velocity = Vec3::Zero();  // m/s, lab frame
  Vec3 angular_velocity = Vec3::Zero();  // rad/s
};

// Fills `packing`'s grains from `atoms` (its cell and material already set): grains in
// increasing id; positions minus `origin`, folded into the cell (in-range coordinates kept
// bit for bit); velocities u = v - e.x with e the cell's strain rate; Material::density
// from the atoms' common density when they give one. Throws FileError "NAME:LINE: what" for
// a repeated id or a density that differs from the first atom's (one material).
void fill_grains_from_lammps(std::vector<LammpsAtom>& atoms, const Vec3& origin,
                             const std::string& name, Packing* packing);

// Lab-frame velocity of grain k, u_k + e.x_k (LAMMPS's velocities).
Vec3 lab_velocity(const Packing& packing, int k);

// "granpack state: units = si, pressure = ..., strain_rate = e1 e2 e3": the metadata line
// of the LAMMPS files granpack writes (a data file's title).
std::string granpack_lammps_title(const Packing& packing);

// Reads the keys of granpack_lammps_title back into `packing` (cell strain rate, pressure,
// material) when `title` is one; true if it was. Throws FileError at `line` on a malformed
// value.
bool read_granpack_lammps_title(const std::string& title, const std::string& name, long line,
                                Packing* packing);

}  // namespace granpack::detail
