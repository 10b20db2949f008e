// LAMMPS data and dump files: round trips, the files LAMMPS itself writes, and errors
// that name the file and the line.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "approx.hpp"
#include "io_support.hpp"
#include "io/state_io.hpp"
#include "model/errors.hpp"
#include "model/packing.hpp"

using namespace granpack;
using namespace granpack::test_io;

namespace {

// What LAMMPS 29 Sep 2021 (Debian's) writes for three spheres with `write_data` and
// `dump custom ... id type xs ys zs diameter mass vx vy vz omegax omegay omegaz` with
// dump_modify units yes time yes (two frames), shortened to what matters here.
const std::vector<std::string> kDataLines = {
    "LAMMPS data file via write_data, version 29 Sep 2021, timestep = 0",  // 1
    "",                                                                  // 2
    "3 atoms",                                                           // 3
    "1 atom types",                                                      // 4
    "",                                                                  // 5
    "-0.001 0.009 xlo xhi",                                              // 6
    "0 0.01 ylo yhi",                                                    // 7
    "0 0.01 zlo zhi",                                                    // 8
    "",                                                                  // 9
    "Atoms # sphere",                                                    // 10
    "",                                                                  // 11
    "3 1 0.002 2500 0.0085 0.009 0.001 0 0 0",                           // 12
    "1 1 0.002 2500 0.001 0.001 0.001 0 0 0",                            // 13
    "2 1 0.002 2500 0.0029 0.001 0.001 1 0 0",                           // 14
    "",                                                                  // 15
    "Velocities",                                                        // 16
    "",                                                                  // 17
    "1 0.1 0 0 0 0 0",                                                   // 18
    "2 0.1 0 0 0 0 5",                                                   // 19
    "3 0.1 0 0 0 0 0"};                                                  // 20

const std::vector<std::string> kDumpLines = {
    "ITEM: UNITS",                                                              // 1
    "si",                                                                       // 2
    "ITEM: TIME",                                                               // 3
    "0",                                                                        // 4
    "ITEM: TIMESTEP",                                                           // 5
    "0",                                                                        // 6
    "ITEM: NUMBER OF ATOMS",                                                    // 7
    "2",                                                                        // 8
    "ITEM: BOX BOUNDS pp pp pp",                                                // 9
    "-1.0000000000000000e-03 8.9999999999999993e-03",                           // 10
    "0.0000000000000000e+00 1.0000000000000000e-02",                            // 11
    "0.0000000000000000e+00 1.0000000000000000e-02",                            // 12
    "ITEM: ATOMS id type xs ys zs diameter mass vx vy vz omegax omegay omegaz",  // 13
    "1 1 0.2 0.1 0.1 0.002 1.0472e-05 0.1 0 0 0 0 0",                           // 14
    "2 1 0.39 0.1 0.1 0.002 1.0472e-05 0.1 0 0 0 0 0",                          // 15
    "ITEM: TIMESTEP",                                                           // 16
    "1",                                                                        // 17
    "ITEM: NUMBER OF ATOMS",                                                    // 18
    "3",                                                                        // 19
    "ITEM: BOX BOUNDS pp pp pp",                                                // 20
    "-0.001 0.009",                                                             // 21
    "0 0.01",                                                                   // 22
    "0 0.01",                                                                   // 23
    "ITEM: ATOMS id type xs ys zs diameter mass vx vy vz omegax omegay omegaz",  // 24
    "3 1 0.95 0.9 0.1 0.002 1.0472e-05 0.1 0 0 0 0 0",                          // 25
    "1 1 0.2 0.1 0.1 0.002 1.0472e-05 0.1 0 0 0 0 0",                           // 26
    "2 1 0.39 0.1 0.1 0.002 1.0472e-05 0.1 0 0 0 0 7"};                         // 27

// A packing at rest in its cell (strain rate 0): LAMMPS's lab-frame velocities are then
// granpack's own, bit for bit.
Packing packing_with_cell_at_rest(unsigned seed) {
  Packing p = random_packing(seed, 40, 25);
  p.cell.strain_rate.setZero();
  return p;
}

}  // namespace

TEST_CASE("io: LAMMPS data round trip keeps cell, material, positions, radii, velocities") {
  TempDir dir("lmp-data-rt");
  SUBCASE("cell at rest: bitwise") {
    const Packing p = packing_with_cell_at_rest(5);
    const std::string path = dir.file("state.data");
    write_state(p, path);
    const std::string text = read_text(path);
    CHECK(text.rfind("granpack state: units = si, pressure = ", 0) == 0);
    CHECK(text.find("\n40 atoms\n1 atom types\n") != std::string::npos);
    CHECK(text.find("\nAtoms # sphere\n\n1 1 ") != std::string::npos);
    const Packing q = read_state(path);
    check_bitwise_equal(p, q, false);
    CHECK(q.contacts.size() == 0);  // a data file carries no contact history
  }
  SUBCASE("a straining cell: lab-frame velocities u + e.x written, u read back") {
    const Packing p = random_packing(6, 30, 0);
    REQUIRE(p.cell.strain_rate.norm() > 0.0);
    const std::string path = dir.file("moving.lmpdata");
    write_state(p, path);
    const Packing q = read_state(path);
    CHECK(bits(q.cell.strain_rate[2]) == bits(p.cell.strain_rate[2]));
    REQUIRE(q.size() == p.size());
    double worst = 0.0;
    for (int k = 0; k < p.size(); ++k) {
      const Vec3 affine = p.cell.strain_rate.cwiseProduct(p.position[k]);
      worst = std::max(worst, (q.velocity[k] - p.velocity[k]).norm() /
                                  (affine.norm() + p.velocity[k].norm()));
    }
    CHECK(worst < 1e-15);
    // Grain 0 as LAMMPS sees it: the lab velocity.
    const std::string text = read_text(path);
    const std::size_t at = text.find("\nVelocities\n\n1 ");
    REQUIRE(at != std::string::npos);
    const double vx = std::stod(text.substr(at + 15, 40));
    CHECK(vx == granpack::test::approx(p.velocity[0][0] + p.cell.strain_rate[0] * p.position[0][0]));
  }
  SUBCASE("at rest: no Velocities section") {
    Packing p = packing_with_cell_at_rest(7);
    for (int k = 0; k < p.size(); ++k) {
      p.velocity[k].setZero();
      p.angular_velocity[k].setZero();
    }
    const std::string path = dir.file("rest.data");
    write_state(p, path);
    CHECK(read_text(path).find("Velocities") == std::string::npos);
    check_bitwise_equal(p, read_state(path), false);
  }
}

TEST_CASE("io: a data file as LAMMPS writes it: ids in any order, image flags, the origin") {
  TempDir dir("lmp-data-foreign");
  const std::string path = dir.file("lammps.data");
  write_text(path, join_lines(kDataLines, {}));
  const Packing p = read_state(path);
  const Material defaults;
  CHECK(p.material.young == defaults.young);  // not in a LAMMPS data file
  CHECK(p.material.friction == defaults.friction);
  CHECK(p.material.density == 2500.0);
  CHECK(p.pressure == 0.0);
  CHECK(p.cell.length[0] == granpack::test::approx(0.01));
  CHECK(p.cell.length[1] == 0.01);
  REQUIRE(p.size() == 3);
  // Grains in id order; x minus xlo = -0.001.
  CHECK(p.position[0][0] == granpack::test::approx(0.002));
  CHECK(p.position[1][0] == granpack::test::approx(0.0039));
  CHECK(p.position[2][0] == granpack::test::approx(0.0095));
  CHECK(p.position[2][1] == 0.009);
  for (int k = 0; k < 3; ++k) CHECK(p.radius[k] == 0.001);
  CHECK(p.velocity[1] == Vec3(0.1, 0, 0));
  CHECK(p.angular_velocity[1] == Vec3(0, 0, 5));
  CHECK(p.angular_velocity[2] == Vec3::Zero());
  CHECK(p.contacts.size() == 0);

  // Masses, Pair Coeffs and comments are skipped; Velocities are optional.
  const std::string extra = dir.file("extra.data");
  write_text(extra, join_lines(kDataLines, {{4, "1 atom types # one material"},
                                             {9, "\nMasses\n\n1 1.0472e-05\n\nPair Coeffs # granular\n\n1 hertz/material 7e10 0 0.3"},
                                             {16, "\x01"}, {17, "\x01"}, {18, "\x01"}, {19, "\x01"},
                                             {20, "\x01"}}));
  const Packing q = read_state(extra);
  REQUIRE(q.size() == 3);
  CHECK(q.velocity[0] == Vec3::Zero());
  CHECK(q.position[1][0] == granpack::test::approx(0.0039));
}

TEST_CASE("io: LAMMPS data parse errors give the file name and line") {
  TempDir dir("lmp-data-bad");
  check_bad_cases(
      dir, ".data", kDataLines,
      {
          {{{1, "LAMMPS data file via write_data, version 2 Aug 2023, timestep = 0, units = real"}},
           1,
           "units = real"},
          {{{3, "three atoms"}}, 3, "atoms: 'three' is not an integer"},
          {{{3, "3 grains"}}, 3, "unknown header line '3 grains'"},
          {{{5, "2 bonds"}}, 5, "sphere packings only"},
          {{{5, "0 0.001 0 xy xz yz"}}, 5, "rectangular cells only"},
          {{{8, "\x01"}}, 9, "lacks the 'zlo zhi' line"},
          {{{6, "0.009 -0.001 xlo xhi"}}, 6, "must have hi > lo"},
          {{{3, "\x01"}}, 9, "before the header's 'N atoms' line"},
          {{{10, "Atoms # atomic"}}, 10, "atom_style 'atomic'"},
          {{{13, "1 1 0.002 2500 0.001 0.001"}}, 13, "expected 7 fields"},
          {{{13, "1 1 0.002 2500 0.001 abc 0.001"}}, 13, "atom id 1 y: 'abc' is not a number"},
          {{{13, "3 1 0.002 2500 0.001 0.001 0.001"}}, 13, "atom id 3 is given twice (also line 12)"},
          {{{14, "2 1 0.002 2600 0.0029 0.001 0.001"}}, 14, "density 2600 kg/m^3 differs from atom id 1's 2500"},
          {{{13, "1 1 0 2500 0.001 0.001 0.001"}}, 13, "diameter > 0"},
          {{{13, "0 1 0.002 2500 0.001 0.001 0.001"}}, 13, "ids must be positive"},
          {{{18, "9 0.1 0 0 0 0 0"}}, 18, "atom id 9 is not in the Atoms section"},
          {{{19, "1 0.1 0 0 0 0 0"}}, 19, "atom id 1 is given twice"},
          {{{18, "1 0.1 0 0"}}, 18, "expected 7 fields (id vx vy vz wx wy wz"},
          {{{19, "\x01"}, {20, "\x01"}}, 18, "unexpected end of file in section 'Velocities': expected 3 entries, found 1"},
          {{{15, "\nEllipsoids\n"}}, 16, "section 'Ellipsoids' is not supported"},
          {{{15, "\n3.5 atoms"}}, 16, "expected a section keyword"},
          {{{10, "Velocities"}}, 10, "'Velocities' before 'Atoms'"},
      });
  write_text(dir.file("empty.data"), "");
  CHECK(read_error(dir.file("empty.data")).find(dir.file("empty.data") + ":1: empty file") == 0);
}

TEST_CASE("io: LAMMPS dump round trip, and the last frame of a LAMMPS run") {
  TempDir dir("lmp-dump");
  SUBCASE("round trip: positions, radii and velocities bitwise; density through the mass") {
    const Packing p = packing_with_cell_at_rest(8);
    const std::string path = dir.file("state.dump");
    write_state(p, path);
    CHECK(read_text(path).rfind("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n40\nITEM: BOX BOUNDS pp pp pp\n", 0) == 0);
    Packing q = read_state(path);
    CHECK(q.material.density == granpack::test::approx(p.material.density).epsilon(1e-14));
    CHECK(q.material.young == Material().young);  // a dump has no place for it
    q.material = p.material;
    q.pressure = p.pressure;
    check_bitwise_equal(p, q, false);
  }
  SUBCASE("as LAMMPS writes it: units and time items, scaled positions, diameters") {
    const std::string path = dir.file("run.lammpstrj");
    write_text(path, join_lines(kDumpLines, {}));
    const Packing p = read_state(path);
    REQUIRE(p.size() == 3);  // the last frame
    CHECK(p.cell.length[1] == 0.01);
    CHECK(p.position[0][0] == granpack::test::approx(0.002));  // xs 0.2 of 0.01, minus xlo
    CHECK(p.position[2][0] == granpack::test::approx(0.0095));
    CHECK(p.position[2][1] == granpack::test::approx(0.009));
    CHECK(p.radius[1] == 0.001);
    CHECK(p.angular_velocity[1] == Vec3(0, 0, 7));
    CHECK(p.velocity[0] == Vec3(0.1, 0, 0));
    // mass 1.0472e-05 kg of a 2 mm sphere (as precise as the dump prints it).
    CHECK(p.material.density == granpack::test::approx(2500.0).epsilon(1e-5));
  }
  SUBCASE("unwrapped positions and radii, no velocities") {
    const std::string path = dir.file("unwrapped.dump");
    write_text(path,
               "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n"
               "0 0.01\n0 0.01\n0 0.01\nITEM: ATOMS id xu yu zu radius c_extra\n"
               "2 0.0105 0.001 0.001 0.001 3\n1 -0.002 0.005 0.005 0.001 4\n");
    const Packing p = read_state(path);
    REQUIRE(p.size() == 2);
    CHECK(p.position[0][0] == granpack::test::approx(0.008));  // folded into the cell
    CHECK(p.position[1][0] == granpack::test::approx(0.0005));
    CHECK(p.velocity[0] == Vec3::Zero());
    CHECK(p.material.density == Material().density);
  }
}

TEST_CASE("io: LAMMPS dump parse errors give the file name and line") {
  TempDir dir("lmp-dump-bad");
  check_bad_cases(
      dir, ".dump", kDumpLines,
      {
          {{{2, "real"}}, 2, "units 'real'"},
          {{{20, "ITEM: BOX BOUNDS pp ff pp"}}, 20, "boundary 'ff'"},
          {{{20, "ITEM: BOX BOUNDS xy xz yz pp pp pp"}}, 20, "rectangular cells only"},
          {{{24, "ITEM: ATOMS id type xs ys zs mass"}}, 24, "lacks 'radius' (or 'diameter')"},
          {{{24, "ITEM: ATOMS type xs ys zs diameter mass vx vy vz omegax omegay omegaz"}}, 24, "lacks the 'id' column"},
          {{{24, "ITEM: ATOMS id type xs ys diameter mass vx vy vz omegax omegay omegaz"}}, 24, "lacks positions"},
          {{{24, "ITEM: ATOMS id type xs ys zs diameter mass vx vy q omegax omegay omegaz"}}, 24, "some but not all of vx vy vz"},
          {{{26, "1 1 0.2 0.1 0.1 0.002"}}, 26, "expected 13 fields"},
          {{{26, "1 1 0.2 0.1 zero 0.002 1.0472e-05 0.1 0 0 0 0 0"}}, 26, "atom id 1 position: 'zero' is not a number"},
          {{{26, "3 1 0.2 0.1 0.1 0.002 1.0472e-05 0.1 0 0 0 0 0"}}, 26, "atom id 3 is given twice (also line 25)"},
          {{{26, "1 1 0.2 0.1 0.1 0.002 2e-05 0.1 0 0 0 0 0"}}, 27, "atom id 2: density"},
          {{{26, "1 1 0.2 0.1 0.1 -0.002 1.0472e-05 0.1 0 0 0 0 0"}}, 26, "radius > 0"},
          {{{19, "4"}}, 27, "expected 4 atoms, found 3"},
          {{{18, "ITEM: NUMBER OF GRAINS"}}, 18, "unknown item"},
          {{{5, "ITEM: TIMESTAMP"}}, 5, "expected 'ITEM: TIMESTEP'"},
          {{{16, "TIMESTEP"}}, 16, "expected an 'ITEM:' line"},
          {{{24, "\x01"}, {25, "\x01"}, {26, "\x01"}, {27, "\x01"}}, 23, "no 'ITEM: ATOMS'"},
          {{{20, "\x01"}, {21, "\x01"}, {22, "\x01"}, {23, "\x01"}}, 20, "'ITEM: ATOMS' before 'ITEM: BOX BOUNDS'"},
      });
  write_text(dir.file("empty.dump"), "\n");
  CHECK(read_error(dir.file("empty.dump")).find(dir.file("empty.dump") + ":1: empty file") == 0);
}

TEST_CASE("io: LAMMPS extensions choose the format") {
  CHECK(state_format_for_path("a.data") == StateFormat::kLammpsData);
  CHECK(state_format_for_path("dir/a.LMPDATA") == StateFormat::kLammpsData);
  CHECK(state_format_for_path("a.dump") == StateFormat::kLammpsDump);
  CHECK(state_format_for_path("a.lammpstrj") == StateFormat::kLammpsDump);
  CHECK(state_format_for_path("a.lammpsdump") == StateFormat::kLammpsDump);
  CHECK(state_format_for_path("data.peptide") == StateFormat::kNative);
  CHECK(state_format_for_path("a.data.gps") == StateFormat::kNative);
}
