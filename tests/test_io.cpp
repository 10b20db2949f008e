// State-file input/output: exact round trips, format choice, error messages, atomic writes.
#include <doctest/doctest.h>

#include "approx.hpp"
#include "io_support.hpp"
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "io/native_state.hpp"
#include "io/json_file.hpp"
#include "io/state_io.hpp"
#include "io/xyz_state.hpp"
#include "model/errors.hpp"
#include "model/packing.hpp"

namespace fs = std::filesystem;
using namespace granpack;

using namespace granpack::test_io;

namespace {

const std::vector<std::string> kNativeLines = {"granpack-state 1",                       // 1
                                               "cell.length 0.01 0.01 0.01",             // 2
                                               "pressure 1000",                          // 3
                                               "grains 3",                               // 4
                                               "0 0.001 0.001 0.001 0.001 0 0 0 0 0 0",  // 5
                                               "1 0.001 0.003 0.001 0.001 0 0 0 0 0 0",  // 6
                                               "2 0.001 0.005 0.001 0.001 0 0 0 0 0 0",  // 7
                                               "contacts 1",                             // 8
                                               "0 1 0 0 0 1 0 0 1e-6",                   // 9
                                               "end"};                                   // 10

const std::vector<std::string> kXyzLines = {
    "3",                                                                                 // 1
    "Lattice=\"0.01 0 0 0 0.01 0 0 0 0.01\" Properties=species:S:1:pos:R:3:radius:R:1",  // 2
    "G 0.001 0.001 0.001 0.001",                                                         // 3
    "G 0.003 0.001 0.001 0.001",                                                         // 4
    "G 0.005 0.001 0.001 0.001"};                                                        // 5


}  // namespace

TEST_CASE("io: native round trip is bitwise exact") {
  const Packing p = random_packing(7, 80, 120);
  std::ostringstream out;
  write_native_state(p, out);
  std::istringstream in(out.str());
  const Packing q = read_native_state(in, "memory");
  check_bitwise_equal(p, q, true);

  TempDir dir("native-rt");
  const std::string path = dir.file("state.gps");
  write_state(p, path);
  const Packing r = read_state(path);
  check_bitwise_equal(p, r, true);
  CHECK(read_text(path) == out.str());  // deterministic text, same through both paths

  // Writing what was read gives the same bytes again.
  write_state(r, dir.file("again.gps"));
  CHECK(read_text(dir.file("again.gps")) == out.str());
  CHECK(dir.entries().size() == 2);  // no temporaries left behind
}

TEST_CASE("io: the sub-ulp parts of the positions (fine section) round-trip bit for bit") {
  Packing p = random_packing(11, 40, 30);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  p.position_fine.resize(p.size());
  for (int k = 0; k < p.size(); ++k)
    for (int a = 0; a < 3; ++a) {
      const double x = p.position[k][a];
      p.position_fine[k][a] = u(rng) * (std::nextafter(x, 1.0) - x);  // |lo| <= ulp/2
    }
  p.cell.length_fine = Vec3(1e-19, -2.5e-20, 0.0);
  std::ostringstream out;
  write_native_state(p, out);
  CHECK(out.str().find("\nfine 40\n") != std::string::npos);
  CHECK(out.str().find("\ncell.length_fine 1e-19 -2.5e-20 0\n") != std::string::npos);
  std::istringstream in(out.str());
  const Packing q = read_native_state(in, "memory");
  check_bitwise_equal(p, q, true);
  // A packing without them writes no fine section and reads back without them.
  p.position_fine.clear();
  p.cell.length_fine.setZero();
  std::ostringstream plain;
  write_native_state(p, plain);
  CHECK(plain.str().find("fine") == std::string::npos);
  std::istringstream in2(plain.str());
  CHECK_FALSE(read_native_state(in2, "memory").has_fine_positions());
}

TEST_CASE("io: native reader takes comments, blank lines, any header order and defaults") {
  TempDir dir("native-lenient");
  const std::string path = dir.file("hand.state");
  write_text(path,
             "granpack-state 1   # written by hand\r\n"
             "\n"
             "# the cell\n"
             "pressure +1e4\n"
             "material.friction 0.5\n"
             "cell.length 0.01 0.011 0.012  # m\n"
             "grains 2\n"
             "# index radius x y z vx vy vz wx wy wz\n"
             "0 0.001 0.001 0.001 0.001 0 0 0 0 0 0\n"
             "\n"
             "1 0.001 0.003 0.001 0.001 1 2 3 4 5 6\n"
             "contacts 0\n"
             "end\n"
             "# trailing comment\n");
  const Packing p = read_state(path);
  const Material defaults;
  CHECK(p.pressure == 1e4);
  CHECK(p.material.friction == 0.5);
  CHECK(p.material.young == defaults.young);
  CHECK(p.material.damping == defaults.damping);
  CHECK(p.cell.length == Vec3(0.01, 0.011, 0.012));
  CHECK(p.cell.strain_rate == Vec3::Zero());
  REQUIRE(p.size() == 2);
  CHECK(p.velocity[1] == Vec3(1, 2, 3));
  CHECK(p.angular_velocity[1] == Vec3(4, 5, 6));
  CHECK(p.contacts.size() == 0);
}

TEST_CASE("io: xyz round trip is exact for cell, material, positions, radii, velocities") {
  TempDir dir("xyz-rt");
  Packing p = random_packing(11, 50, 30);

  SUBCASE("with velocities") {
    const std::string path = dir.file("state.xyz");
    write_state(p, path);
    CHECK(read_text(path).find("velo:R:3:omega:R:3") != std::string::npos);
    const Packing q = read_state(path);
    check_bitwise_equal(p, q, false);
    CHECK(q.contacts.size() == 0);  // XYZ carries no contact history
  }
  SUBCASE("at rest: no velocity columns, velocities read back as zero") {
    for (int k = 0; k < p.size(); ++k) {
      p.velocity[k].setZero();
      p.angular_velocity[k].setZero();
    }
    const std::string path = dir.file("state.extxyz");
    write_state(p, path);
    const std::string text = read_text(path);
    CHECK(text.find("velo") == std::string::npos);
    CHECK(text.find("Properties=species:S:1:pos:R:3:radius:R:1 ") != std::string::npos);
    check_bitwise_equal(p, read_state(path), false);
  }
}

TEST_CASE("io: xyz reader takes foreign column orders, extra columns and absent keys") {
  TempDir dir("xyz-foreign");
  const std::string path = dir.file("ovito.xyz");
  write_text(path,
             "2\n"
             "Properties=id:I:1:Radius:R:1:velo:R:3:species:S:1:pos:R:3:c_pe:R:1 Time=3.5 "
             "Lattice=\"0.01 0.0 0.0 0.0 0.02 0.0 0.0 0.0 0.03\" pbc=\"T T T\" "
             "Origin=\"-0.005 0 0\"\n"
             "1 0.001 1 2 3 A -0.004 0.001 0.001 7.5\n"
             "2 0.002 0 0 0 B 0.006 0.021 -0.002 7.5\n");
  const Packing p = read_state(path);
  const Material defaults;
  CHECK(p.material.young == defaults.young);
  CHECK(p.material.friction == defaults.friction);
  CHECK(p.pressure == 0.0);
  CHECK(p.cell.length == Vec3(0.01, 0.02, 0.03));
  REQUIRE(p.size() == 2);
  CHECK(p.radius[0] == 0.001);
  CHECK(p.radius[1] == 0.002);
  CHECK(p.velocity[0] == Vec3(1, 2, 3));
  CHECK(p.angular_velocity[0] == Vec3::Zero());
  CHECK(p.position[0][0] == granpack::test::approx(0.001));  // origin subtracted
  CHECK(p.position[0][1] == 0.001);
  // Outside the cell: folded in.
  CHECK(p.position[1][0] == granpack::test::approx(0.001));
  CHECK(p.position[1][1] == granpack::test::approx(0.001));
  CHECK(p.position[1][2] == granpack::test::approx(0.028));
}

TEST_CASE("io: format is chosen by the file extension") {
  CHECK(state_format_for_path("a.xyz") == StateFormat::kExtendedXyz);
  CHECK(state_format_for_path("dir/a.extxyz") == StateFormat::kExtendedXyz);
  CHECK(state_format_for_path("A.XYZ") == StateFormat::kExtendedXyz);
  CHECK(state_format_for_path("a.gps") == StateFormat::kNative);
  CHECK(state_format_for_path("a.state") == StateFormat::kNative);
  CHECK(state_format_for_path("a") == StateFormat::kNative);
  CHECK(state_format_for_path("run.xyz/a") == StateFormat::kNative);
  CHECK(state_format_for_path("a.xyz.gps") == StateFormat::kNative);

  TempDir dir("format");
  const Packing p = random_packing(3, 20, 10);
  for (const std::string name : {"s.gps", "s.state", "noext"}) {
    write_state(p, dir.file(name));
    CHECK(read_text(dir.file(name)).rfind("granpack-state 1\n", 0) == 0);
    CHECK(read_state(dir.file(name)).contacts.size() == 10);
  }
  for (const std::string name : {"s.xyz", "s.extxyz", "s.XYZ"}) {
    write_state(p, dir.file(name));
    CHECK(read_text(dir.file(name)).rfind("20\nLattice=\"", 0) == 0);
    CHECK(read_state(dir.file(name)).contacts.size() == 0);
  }
  // A native file with an .xyz name is read as XYZ and rejected on line 1.
  std::ofstream(dir.file("native.xyz")) << read_text(dir.file("s.gps"));
  CHECK(read_error(dir.file("native.xyz")).find(dir.file("native.xyz") + ":1: ") == 0);
}

TEST_CASE("io: native parse errors give the file name and line") {
  TempDir dir("native-bad");
  const std::string pad = "0 0 0 0 0 0";
  check_bad_cases(
      dir, ".gps", kNativeLines,
      {
          {{{6, "1 0.001 0.003 0.001 0.001 0 0 0 0"}},
           6,
           "expected 11 numbers for grain 1, found 9"},
          {{{7, "2 0.001 0.005 abc 0.001 " + pad}}, 7, "grain 2 y: 'abc' is not a number"},
          {{{9, "0 1 0 0 0 1 0 0 1e-6x"}}, 9, "'1e-6x' is not a number"},
          {{{6, "1.5 0.001 0.003 0.001 0.001 " + pad}}, 6, "'1.5' is not an integer"},
          {{{1, "granpack-state 2"}}, 1, "unsupported format version 2"},
          {{{1, "granpack-state"}}, 1, "not a granpack state file"},
          {{{1, "3"}}, 1, "not a granpack state file"},
          {{{3, "presure 1000"}}, 3, "unknown keyword 'presure'"},
          {{{3, "cell.length 0.01 0.01 0.01"}}, 3, "'cell.length' is given twice"},
          {{{2, "cell.length 0.01 0.01"}}, 2, "expected 3 numbers after 'cell.length', found 2"},
          {{{2, "pressure 1"}, {3, "pressure 2"}}, 3, "given twice"},
          {{{2, "# no cell"}}, 4, "'cell.length' must be given before 'grains'"},
          {{{4, "grains 4"}}, 8, "expected 4 grains, found 3 before 'contacts'"},
          {{{4, "grains 2"}}, 7, "more grain lines than the 2 declared"},
          {{{4, "grains -1"}}, 4, "out of range"},
          {{{4, "grains three"}}, 4, "'three' is not an integer"},
          {{{8, "contacts 2"}}, 10, "expected 2 contacts, found 1 before 'end'"},
          {{{8, "contacts 0"}}, 9, "more contact lines than the 0 declared"},
          {{{6, "5 0.001 0.003 0.001 0.001 " + pad}}, 6, "expected index 1, found 5"},
          {{{9, "0 3 0 0 0 1 0 0 1e-6"}}, 9, "0 <= i < j < 3"},
          {{{9, "1 1 0 0 0 1 0 0 1e-6"}}, 9, "0 <= i < j < 3"},
          {{{7, "\x01"}, {8, "\x01"}, {9, "\x01"}, {10, "\x01"}},
           6,
           "unexpected end of file: expected 3 grains, found 2"},
          {{{10, "\x01"}}, 9, "unexpected end of file: expected 'end'"},
          {{{10, "end\n0 1 2"}}, 11, "unexpected content after 'end'"},
          {{{7, kNativeLines[6] + "\nfine 2\n0 0 0 0\n1 0 0 0"}}, 8, "must list all 3 grains"},
          {{{7, kNativeLines[6] + "\nfine 3\n0 0 0 0\n1 0 0\n2 0 0 0"}},
           10,
           "expected 4 numbers for fine position 1, found 3"},
          {{{7, kNativeLines[6] + "\nfine 3\n0 0 0 0\n2 0 0 0\n1 0 0 0"}},
           10,
           "expected index 1, found 2"},
          {{{7, kNativeLines[6] + "\nfine 3\n0 0 0 0\n1 0 0 0"}},
           11,
           "expected 3 fine positions, found 2 before 'contacts'"},
          {{{7, kNativeLines[6] + "\nfine 3\n0 0 0 0\n1 0 0 0\n2 0 0 0\n3 0 0 0"}},
           12,
           "more fine-position lines than the 3 declared by 'fine 3'"},
      });
  // A repeated contact pair.
  const std::string path = dir.file("twice.gps");
  write_text(path, join_lines(kNativeLines,
                              {{8, "contacts 2"}, {9, "0 1 0 0 0 1 0 0 1e-6\n0 1 0 0 0 1 0 0 0"}}));
  CHECK(read_error(path).find(path + ":10: contact 1: pair (0, 1) is listed twice") == 0);
  // An empty file.
  write_text(dir.file("empty.gps"), "");
  CHECK(read_error(dir.file("empty.gps")).find(dir.file("empty.gps") + ":1: empty file") == 0);
}

TEST_CASE("io: xyz parse errors give the file name and line") {
  TempDir dir("xyz-bad");
  const std::string props = " Properties=species:S:1:pos:R:3:radius:R:1";
  check_bad_cases(
      dir, ".xyz", kXyzLines,
      {
          {{{2, "Lattice=\"0.01 0.001 0 0 0.01 0 0 0 0.01\"" + props}},
           2,
           "rectangular cells only"},
          {{{2, "Lattice=\"0.01 0 0 0 0.01 0 0 1e-9 0.01\"" + props}},
           2,
           "entry 2 of vector 3 is 1e-9"},
          {{{2, "Lattice=\"0.01 0 0 0 0.01 0 0 0\"" + props}}, 2, "expected 9 numbers"},
          {{{2, "Lattice=\"0.01 0 0 0 0.01 0 0 0 0.01\" Properties=species:S:1:pos:R:3"}},
           2,
           "Properties lacks 'radius:R:1'"},
          {{{2, "Lattice=\"0.01 0 0 0 0.01 0 0 0 0.01\""}}, 2, "lacks 'radius:R:1'"},
          {{{2,
             "Lattice=\"0.01 0 0 0 0.01 0 0 0 0.01\" "
             "Properties=species:S:1:radius:R:1"}},
           2,
           "lacks 'pos:R:3'"},
          {{{2,
             "Lattice=\"0.01 0 0 0 0.01 0 0 0 0.01\" "
             "Properties=species:S:1:pos:R:3:radius:I:1"}},
           2,
           "'radius' must be radius:R:1, found radius:I:1"},
          {{{2, "Lattice=\"0.01 0 0 0 0.01 0 0 0 0.01\" Properties=species:S:1:pos:R"}},
           2,
           "name:type:count"},
          {{{2, props}}, 2, "missing Lattice"},
          {{{2, "Lattice=\"0.01 0 0 0 0.01 0 0 0 0.01" + props}}, 2, "unterminated quoted"},
          {{{2, "Lattice=\"0.01 0 0 0 0.01 0 0 0 0.01\"" + props + " pbc=\"T T F\""}},
           2,
           "periodic in all three directions"},
          {{{2, "Lattice=\"0.01 0 0 0 0.01 0 0 0 0.01\"" + props + " young=hard"}},
           2,
           "young: 'hard' is not a number"},
          {{{4, "G 0.003 0.001 0.001"}}, 4, "expected 5 fields for grain 1"},
          {{{5, "G 0.005 x 0.001 0.001"}}, 5, "grain 2 pos: 'x' is not a number"},
          {{{3, "G 0.001 0.001 0.001 big"}}, 3, "grain 0 radius: 'big' is not a number"},
          {{{1, "4"}}, 5, "unexpected end of file: expected 4 grains, found 3"},
          {{{1, "2"}}, 5, "unexpected content after the 2 grains"},
          {{{1, "three"}}, 1, "number of grains"},
          {{{1, "3 grains"}}, 1, "number of grains"},
      });
}

TEST_CASE("io: a packing that fails validation is reported with the file name") {
  TempDir dir("invalid");
  const std::string gps = dir.file("neg.gps");
  write_text(gps, join_lines(kNativeLines, {{7, "2 -0.001 0.005 0.001 0.001 0 0 0 0 0 0"}}));
  CHECK(read_error(gps).find(gps + ": grain 2: radius") == 0);

  const std::string mat = dir.file("mat.gps");
  write_text(mat, join_lines(kNativeLines, {{3, "material.poisson 0.7"}}));
  CHECK(read_error(mat).find(mat + ": Material::poisson = 0.7. Violated constraint: -1 < poisson < 0.5") == 0);

  const std::string small = dir.file("small.xyz");
  write_text(small, join_lines(kXyzLines, {{2,
                                            "Lattice=\"0.003 0 0 0 0.01 0 0 0 0.01\" "
                                            "Properties=species:S:1:pos:R:3:radius:R:1"}}));
  CHECK(read_error(small).find(small + ": cell length L1") == 0);
}

TEST_CASE("io: reading a missing file names it") {
  TempDir dir("missing");
  for (const std::string name : {"nope.gps", "nope.xyz"}) {
    const std::string path = dir.file(name);
    try {
      read_state(path);
      FAIL("no exception");
    } catch (const FileError&) {
      FAIL("a missing file is not a FileError");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).find("cannot open " + path) == 0);
    }
  }
  CHECK_THROWS_WITH_AS(read_state(dir.path().string()), doctest::Contains("is a directory"),
                       InputError);
}

TEST_CASE("io: a write into an unwritable directory throws and leaves no file") {
  TempDir dir("unwritable");
  const Packing p = random_packing(5, 10, 5);
  std::vector<std::string> targets = {dir.file("no-such-dir/s.gps"), dir.file("no-such-dir/s.xyz")};
  write_text(dir.file("plain"), "a file, not a directory\n");
  targets.push_back(dir.file("plain/s.gps"));
  if (::geteuid() != 0) {  // permission bits do not stop root
    fs::create_directory(dir.file("readonly"));
    fs::permissions(dir.file("readonly"), fs::perms::owner_read | fs::perms::owner_exec);
    targets.push_back(dir.file("readonly/s.gps"));
  }
  for (const std::string& path : targets) {
    CAPTURE(path);
    CHECK(input_error([&] { write_state(p, path); }).find("cannot write " + path) == 0);
    CHECK(!fs::exists(path));
  }
  if (::geteuid() != 0) CHECK(fs::is_empty(dir.file("readonly")));
  CHECK(dir.entries() == std::vector<std::string>{"plain"});
}

TEST_CASE("io: a failed write leaves the old file intact") {
  TempDir dir("failed-write");
  const std::string path = dir.file("state.gps");
  write_state(random_packing(1, 10, 4), path);
  const std::string old = read_text(path);
  REQUIRE(read_state(path).size() == 10);

  SUBCASE("the disk refuses the data half way (file size limit)") {
    const Packing big = random_packing(2, 400, 600);
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {  // the limit and the ignored signal stay in the child
      struct rlimit limit;
      ::getrlimit(RLIMIT_FSIZE, &limit);
      limit.rlim_cur = 4096;
      ::setrlimit(RLIMIT_FSIZE, &limit);
      ::signal(SIGXFSZ, SIG_IGN);
      try {
        write_state(big, path);
      } catch (const InputError& e) {
        ::_exit(std::string(e.what()).find("cannot write " + path) == 0 ? 0 : 2);
      } catch (...) {
        ::_exit(3);
      }
      ::_exit(1);
    }
    int status = 0;
    REQUIRE(::waitpid(child, &status, 0) == child);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
  }
  SUBCASE("the rename fails (a directory is in the way)") {
    const std::string blocked = dir.file("blocked.gps");
    fs::create_directory(blocked);
    write_text(blocked + "/keep", "x");
    const Packing small = random_packing(2, 10, 4);
    CHECK(input_error([&] { write_state(small, blocked); }).find("cannot write " + blocked) == 0);
    CHECK(fs::is_directory(blocked));
    fs::remove_all(blocked);
  }
  SUBCASE("the packing cannot be written (arrays disagree)") {
    Packing broken = random_packing(2, 10, 4);
    broken.velocity.pop_back();
    const std::string why = input_error([&] { write_state(broken, path); });
    CHECK(why.find("cannot write " + path) == 0);
    CHECK(why.find("9 velocities, 10 angular velocities, 10 radii") != std::string::npos);
    // Every format refuses it, saying which writer and which sizes.
    for (const char* ext : {".xyz", ".data", ".dump"}) {
      CAPTURE(ext);
      const std::string other = dir.file(std::string("broken") + ext);
      const std::string msg = input_error([&] { write_state(broken, other); });
      CHECK(msg.find("packing arrays disagree in length (10 positions, 9 velocities") !=
            std::string::npos);
      CHECK(!fs::exists(other));
    }
  }
  CHECK(read_text(path) == old);
  CHECK(dir.entries() == std::vector<std::string>{"state.gps"});  // no temporary left
}

TEST_CASE("io: a run's JSON file that is missing or broken is an InputError naming it") {
  TempDir d("json");
  const std::string good = d.file("summary.json"), bad = d.file("broken.json");
  { std::ofstream(good) << "{\"complete\": true, \"levels_done\": 3}\n"; }
  { std::ofstream(bad) << "{\"complete\": tru"; }
  const nlohmann::json j = read_json_file(good);
  CHECK(j["complete"] == true);
  CHECK(j["levels_done"] == 3);
  for (const std::string& f : {bad, d.file("absent.json")}) {
    CAPTURE(f);
    try {
      (void)read_json_file(f);
      FAIL("no exception");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).find(f) != std::string::npos);
    }
  }
}
