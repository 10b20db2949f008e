// Nothing lost, nothing false (issue 28): impossible inputs refused with their name, states
// that left the model stopped as numerical failures, writes that never destroy, locks,
// bounded reads, and the contact stresses of eqs. (8)-(9).
#include <doctest/doctest.h>
#include <sys/stat.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "analysis/contact_stress.hpp"
#include "analysis/equilibrium.hpp"
#include "common/runaway_guard.hpp"
#include "contact/hertz_mindlin.hpp"
#include "contact/static_forces.hpp"
#include "dem/dem_solver.hpp"
#include "io/directory_lock.hpp"
#include "io/native_state.hpp"
#include "io/state_io.hpp"
#include "io/xyz_state.hpp"
#include "io_support.hpp"
#include "lattice.hpp"
#include "model/errors.hpp"
#include "protocol/cycle_run.hpp"
#include "protocol/ensemble.hpp"
#include "protocol/pressure_cycle.hpp"

using namespace granpack;
using granpack::test_io::read_text;
using granpack::test_io::TempDir;
using granpack::test_io::write_text;

namespace {
const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

Packing small_lattice() {
  Packing p = test::simple_cubic_lattice(3, 1e-3, 0.999e-3, 0.3);
  p.pressure = 1e4;
  return p;
}

std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(nothing thrown)";
}
}  // namespace

TEST_CASE("robust: require_range refuses nan and inf with the name, and prints bounds with %g") {
  const std::string nan_msg = what_of([] { require_range("mu", kNan, 0.0, INFINITY, true); });
  CHECK(nan_msg.find("mu = nan") != std::string::npos);
  const std::string inf_msg = what_of([] { require_range("pressure", kInf, 0.0, INFINITY, false); });
  CHECK(inf_msg.find("pressure = inf") != std::string::npos);
  CHECK(inf_msg.find("finite") != std::string::npos);
  const std::string big = what_of(
      [] { require_range("x", -1.0, 0.0, std::numeric_limits<double>::max(), true); });
  CHECK(big.find("1.79769e+308") != std::string::npos);
  CHECK(big.size() < 80);
}

TEST_CASE("robust: Packing::validate refuses a non-finite pressure, strain rate, cell or material") {
  struct Case {
    const char* name;
    std::function<void(Packing&)> spoil;
  };
  const Case cases[] = {
      {"pressure", [](Packing& p) { p.pressure = kInf; }},
      {"pressure", [](Packing& p) { p.pressure = kNan; }},
      {"strain rate", [](Packing& p) { p.cell.strain_rate[1] = kNan; }},
      {"cell length", [](Packing& p) { p.cell.length[2] = kInf; }},
      {"Material::young", [](Packing& p) { p.material.young = kInf; }},
      {"Material::mu", [](Packing& p) { p.material.friction = kNan; }},
      {"cell lengths from the cell", [](Packing& p) { p.position[3][0] = -1e300; }},
  };
  for (const Case& c : cases) {
    Packing p = small_lattice();
    CHECK_NOTHROW(p.validate());
    c.spoil(p);
    CHECK_THROWS_WITH_AS(p.validate(), doctest::Contains(c.name), InputError);
  }
}

TEST_CASE("robust: a non-finite stress or pressure is never an equilibrium") {
  const Packing p = small_lattice();
  std::vector<Vec3> zero(p.size(), Vec3::Zero());
  Mat3 stress = Mat3::Identity() * 1e4;
  CHECK(check_equilibrium(p, zero, zero, stress, 1e4, {}).equilibrium);
  CHECK_FALSE(check_equilibrium(p, zero, zero, stress, kInf, {}).equilibrium);
  stress(0, 0) = kNan;
  CHECK_FALSE(check_equilibrium(p, zero, zero, stress, 1e4, {}).equilibrium);
  std::vector<Vec3> force = zero;
  force[2][1] = kNan;
  CHECK_FALSE(check_equilibrium(p, force, zero, Mat3::Identity() * 1e4, 1e4, {}).equilibrium);
}

TEST_CASE("robust: the runaway check names the step, the grain and the quantity") {
  Packing p = small_lattice();
  EquilibriumReport ok;
  CHECK(runaway_check(p, ok, 0.0, 7).empty());
  Packing bad = p;
  bad.velocity[4][2] = kNan;
  CHECK(runaway_check(bad, ok, 0.0, 7) == "step 7: grain 4: non-finite velocity");
  bad = p;  // an infinity, not only a NaN, and in each of the grains' arrays
  bad.position[2][0] = kInf;
  CHECK(runaway_check(bad, ok, 0.0, 7) == "step 7: grain 2: non-finite position");
  bad = p;
  bad.angular_velocity[5][1] = -kInf;
  CHECK(runaway_check(bad, ok, 0.0, 7) == "step 7: grain 5: non-finite angular velocity");
  bad = p;
  bad.velocity.back()[2] = kInf;  // the last component the sum reads
  CHECK(runaway_check(bad, ok, 0.0, 7).find("non-finite velocity") != std::string::npos);
  bad = p;
  bad.cell.length *= 0.5;  // Phi = 8 pi/6 / 0.999^3 > 1
  CHECK(runaway_check(bad, ok, 0.0, 9).find("step 9: solid fraction") == 0);
  EquilibriumReport hot;
  hot.kinetic_energy = 1e20;
  CHECK(runaway_check(p, hot, 0.0, 3).find("kinetic energy 1e+20 P a^3") != std::string::npos);
  // h/a = 0.2 between two grains: past the small-strain bound 0.1.
  bad = p;
  bad.position[1] = bad.position[0] + Vec3(0.0, 0.0, 0.8e-3);  // grain 1 is 0's z neighbour
  const double k = hertz_normal_stiffness(p.material.effective_modulus(), 0.25e-3, 0.2e-3);
  const std::string s = runaway_check(bad, ok, k, 5);
  CHECK(s.find("grains 0 and 1 overlap by h/a = 0.2") != std::string::npos);
}

TEST_CASE("robust: DEM at a pressure far out of the state's reach stops as a numerical failure") {
  Packing p = small_lattice();
  DemOptions o;
  o.pressure = 1e-300;  // the lattice carries ~1e4 Pa: loads of 1e304 P a^2
  o.max_steps = 1'000'000;
  DemSolver dem(o);
  const DemSummary s = dem.run(p);
  CHECK(s.termination == Termination::NumericalFailure);
  CHECK(s.steps <= 100);
  CHECK(s.message.find("step") != std::string::npos);
}

TEST_CASE("robust: too few grains to hold a stress are refused, naming the number needed") {
  Packing p;
  p.resize(1);
  p.radius[0] = 0.5e-3;
  p.position[0] = Vec3::Constant(1e-3);
  p.cell.length = Vec3::Constant(2.2e-3);
  DemOptions o;
  o.pressure = 1e4;
  DemSolver dem(o);
  // Equal spheres: Phi <= n pi/48, at least 0.5 needs n = 8.
  CHECK_THROWS_WITH_AS(dem.run(p), doctest::Contains("1 grains cannot hold a stress"), InputError);
  CHECK_THROWS_WITH_AS(dem.run(p), doctest::Contains("at least 8 grains"), InputError);
  Packing eight = test::simple_cubic_lattice(2, 1e-3, 1.05e-3, 0.3);
  CHECK_NOTHROW(require_enough_grains(eight));
}

TEST_CASE("robust: write_state refuses a state it could not read back and keeps the old file") {
  TempDir dir("robust-write");
  const std::string path = dir.file("s.gps");
  Packing p = small_lattice();
  write_state(p, path);
  const std::string before = read_text(path);
  p.position[0][0] = kNan;
  CHECK_THROWS_WITH_AS(write_state(p, path), doctest::Contains("non-finite"), InputError);
  CHECK(read_text(path) == before);
  CHECK(dir.entries().size() == 1);  // no temporary left behind
}

TEST_CASE("robust: a FIFO as output is refused and stays a FIFO, /dev/null is written in place") {
  TempDir dir("robust-fifo");
  const std::string fifo = dir.file("f.gps");
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  CHECK_THROWS_WITH_AS(write_state(small_lattice(), fifo), doctest::Contains("a FIFO"), InputError);
  struct stat st;
  REQUIRE(::stat(fifo.c_str(), &st) == 0);
  CHECK(S_ISFIFO(st.st_mode));
  CHECK_THROWS_WITH_AS(write_text_atomic(dir.path().string(), "x"),
                       doctest::Contains("a directory"), InputError);
  CHECK_NOTHROW(write_state(small_lattice(), "/dev/null"));
  REQUIRE(::stat("/dev/null", &st) == 0);
  CHECK(S_ISCHR(st.st_mode));
}

TEST_CASE("robust: a directory lock refuses a second holder, naming the first, until released") {
  TempDir dir("robust-lock");
  const std::string file = DirectoryLock::file_in(dir.path().string());
  {
    const DirectoryLock first(file, "cycle");
    const std::string holder = "locked by process " + std::to_string(::getpid());
    CHECK_THROWS_WITH_AS(DirectoryLock(file, "cycle"), doctest::Contains(holder.c_str()), InputError);
  }
  CHECK_NOTHROW(DirectoryLock(file, "cycle"));  // released with the first
  const std::string beside = dir.file("out.gps.lock");
  { const DirectoryLock l(beside, "prepare", true); }
  CHECK_FALSE(std::filesystem::exists(beside));
}

TEST_CASE("robust: a cycle plans at most kMaxCycleLevels levels") {
  CHECK(cycle_levels(1e3, 1e8, std::sqrt(10.0)).size() == 21);
  CHECK_THROWS_WITH_AS(cycle_levels(1e4, 1e20, 1.000001), doctest::Contains("at most 1001"),
                       InputError);
  CHECK(cycle_levels(1.0, std::pow(10.0, 50), 10.0).size() == 101);
}

TEST_CASE("robust: readers skip a UTF-8 BOM, stop past their size bound, escape garbage") {
  std::ostringstream text;
  write_native_state(small_lattice(), text);
  std::istringstream with_bom("\xEF\xBB\xBF" + text.str());
  CHECK(read_native_state(with_bom, "bom.gps").size() == 27);

  std::istringstream zeros(std::string(200000, '\0'));
  CHECK_THROWS_WITH_AS(read_native_state(zeros, "zero.gps"), doctest::Contains("line longer than"),
                       FileError);
  // Declared 2 grains, then megabytes of comment lines: past the bound from the count.
  std::string padded = "granpack-state 1\ncell.length 1 1 1\ngrains 2\n";
  for (int k = 0; k < 100000; ++k) padded += "# padding padding padding padding padding\n";
  std::istringstream big(padded);
  CHECK_THROWS_WITH_AS(read_native_state(big, "big.gps"), doctest::Contains("declared counts"),
                       FileError);

  std::istringstream garbage("granpack-state 1\n\x01\x1b[31m\xff\xfe bad\n");
  const std::string msg = what_of([&] { read_native_state(garbage, "g.gps"); });
  CHECK(msg.find("\\x1b") != std::string::npos);
  CHECK(msg.find('\x1b') == std::string::npos);
  CHECK(msg.find('\xff') == std::string::npos);
  CHECK(excerpt(std::string(5000, 'x'), 80).size() < 100);
}

TEST_CASE("robust: duplicate keys are refused in the extended XYZ comment and the LAMMPS title") {
  std::ostringstream text;
  write_xyz_state(small_lattice(), text);
  std::string xyz = text.str();
  const std::size_t at = xyz.find("pressure=");
  REQUIRE(at != std::string::npos);
  xyz.insert(at, "pressure=1 ");
  std::istringstream in(xyz);
  CHECK_THROWS_WITH_AS(read_xyz_state(in, "d.xyz"), doctest::Contains("given twice"), FileError);
}

TEST_CASE("robust: p_max and tau_max of eqs. (8)-(9) at a single Hertz contact") {
  Packing p;
  p.resize(2);
  const double a = 1e-3, h = 1e-6;
  p.radius = {0.5 * a, 0.5 * a};
  p.position[0] = Vec3(1e-3, 1e-3, 1e-3);
  p.position[1] = p.position[0] + Vec3(a - h, 0.0, 0.0);
  p.cell.length = Vec3::Constant(5e-3);
  const ContactForces f = compute_static_forces(p);
  REQUIRE(f.size() == 1);
  const double Et = p.material.effective_modulus();
  const double n = hertz_normal_force(Et, a / 4.0, h);
  // The paper's form for equal spheres: (2 3^(1/3) / pi) E~^(2/3) a^(-2/3) N^(1/3).
  const double paper = 2.0 * std::cbrt(3.0) / M_PI * std::pow(Et / a, 2.0 / 3.0) * std::cbrt(n);
  const ContactStressPeak peak = contact_stress_peak(p, f);
  CHECK(peak.p_max == doctest::Approx(paper).epsilon(1e-9));
  CHECK(peak.tau_max == doctest::Approx(0.31 * paper).epsilon(1e-12));
  CHECK(peak.i == 0);
  CHECK(peak.j == 1);
  // Johnson's p_max = 3 N / (2 pi c^2), c = sqrt(R* h): the same pressure.
  CHECK(peak.p_max == doctest::Approx(3.0 * n / (2.0 * M_PI * (a / 4.0) * h)).epsilon(1e-9));
  p.material.max_shear_stress = 0.5 * peak.tau_max;
  CHECK(elastic_limit_warning(p, peak).find("elastic limit") != std::string::npos);
  p.material.max_shear_stress = 2.0 * peak.tau_max;
  CHECK(elastic_limit_warning(p, peak).empty());
}

// Found by fuzz_ensemble_json (tests/fuzz): a sample's summary.json holding a JSON string
// ("") or a "complete" of another type made aggregate throw nlohmann's type_error, an
// internal error instead of a sample that is simply not complete.
TEST_CASE("robust: aggregate takes a summary.json that is not an object as not complete") {
  TempDir dir("robust-ensemble");
  const std::filesystem::path sample = dir.path() / "sample-0";
  std::filesystem::create_directories(sample);
  std::string header, row = "0,up,10000";
  for (const auto& c : cycle_columns()) header += (header.empty() ? "" : ",") + c;
  for (std::size_t k = 3; k < cycle_columns().size(); ++k) row += ",1";
  write_text((sample / "cycle.csv").string(), header + "\n" + row + "\n");
  for (const char* summary : {"\"\"", "{\"complete\": 5}", "[true]", "{\"complete\": true}"}) {
    write_text((sample / "summary.json").string(), summary);
    EnsembleAggregate agg;
    CHECK_NOTHROW(agg = aggregate_ensemble(dir.path().string()));
    CHECK(agg.samples.size() == 1);
    CHECK(agg.complete.size() == (std::string(summary) == "{\"complete\": true}" ? 1u : 0u));
  }
}
