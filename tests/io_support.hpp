#pragma once
// Helpers of the state-file tests (test_io.cpp, test_io_lammps.cpp): temporary
// directories, random packings with every field populated, bitwise comparison, and the
// messages of the errors a read throws.
#include <doctest/doctest.h>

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

#include <unistd.h>

#include "io/state_io.hpp"
#include "model/errors.hpp"
#include "model/packing.hpp"

namespace granpack::test_io {

namespace fs = std::filesystem;


// A fresh directory under the system temp dir, removed with its contents at scope exit.
class TempDir {
 public:
  explicit TempDir(const std::string& tag)
      : path_(fs::temp_directory_path() /
              ("granpack-io-" + tag + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const fs::path& path() const { return path_; }
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(path_)) names.push_back(e.path().filename());
    return names;
  }

 private:
  fs::path path_;
};

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  REQUIRE(out.good());
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

inline bool same_bits(const Vec3& a, const Vec3& b) {
  return bits(a[0]) == bits(b[0]) && bits(a[1]) == bits(b[1]) && bits(a[2]) == bits(b[2]);
}

// A valid packing with every field populated: random radii (polydisperse), positions in the
// cell, nonzero velocities, and contacts with random history. A few awkward doubles (-0,
// a subnormal, values with no short decimal form) are planted on purpose.
inline Packing random_packing(unsigned seed, int n, int m) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  Packing p;
  p.cell.length = Vec3(0.02 * (1 + 0.1 * u(rng)), 0.021 * (1 + u(rng) / 3), 0.0199 + u(rng) * 1e-5);
  p.cell.strain_rate = Vec3(-1e-3 * u(rng), 2e-4 * u(rng), g(rng) / 7.0);
  p.material.young = 7e10 * (1 + u(rng));
  p.material.poisson = 0.3 * u(rng);
  p.material.friction = u(rng) / 3.0;
  p.material.density = 2500.0 + u(rng);
  p.material.damping = 0.98 * u(rng);
  p.pressure = 1e4 * (1 + u(rng) / 3.0);
  p.resize(n);
  for (int k = 0; k < n; ++k) {
    p.radius[k] = 5e-4 * (0.9 + 0.2 * u(rng));
    for (int a = 0; a < 3; ++a) {
      p.position[k][a] = p.cell.length[a] * u(rng);
      p.velocity[k][a] = 1e-3 * g(rng);
      p.angular_velocity[k][a] = g(rng) / 3.0;
    }
  }
  p.velocity[0][1] = -0.0;
  p.velocity[1][2] = 4.9406564584124654e-324;  // smallest subnormal
  p.angular_velocity[2][0] = 1.0 / 3.0;
  p.angular_velocity[3][1] = -1e300;
  std::set<std::pair<int, int>> pairs;
  while (static_cast<int>(pairs.size()) < m) {
    const int a = static_cast<int>(u(rng) * n), b = static_cast<int>(u(rng) * n);
    if (a != b) pairs.insert({std::min(a, b), std::max(a, b)});
  }
  for (const auto& [a, b] : pairs) {
    Vec3 normal(g(rng), g(rng), g(rng));
    normal.normalize();
    const Vec3 t = Vec3(g(rng), g(rng), g(rng)) * 1e-3;
    p.contacts.push_back(a, b, t - t.dot(normal) * normal, normal, 1e-6 * u(rng));
  }
  p.validate();
  return p;
}

inline void check_bitwise_equal(const Packing& a, const Packing& b, bool with_contacts) {
  CHECK(same_bits(a.cell.length, b.cell.length));
  CHECK(same_bits(a.cell.strain_rate, b.cell.strain_rate));
  CHECK(same_bits(a.cell.length_fine, b.cell.length_fine));
  CHECK(bits(a.material.young) == bits(b.material.young));
  CHECK(bits(a.material.poisson) == bits(b.material.poisson));
  CHECK(bits(a.material.friction) == bits(b.material.friction));
  CHECK(bits(a.material.density) == bits(b.material.density));
  CHECK(bits(a.material.damping) == bits(b.material.damping));
  CHECK(bits(a.pressure) == bits(b.pressure));
  REQUIRE(a.size() == b.size());
  int bad = 0;
  for (int k = 0; k < a.size(); ++k)
    if (bits(a.radius[k]) != bits(b.radius[k]) || !same_bits(a.position[k], b.position[k]) ||
        !same_bits(a.velocity[k], b.velocity[k]) ||
        !same_bits(a.angular_velocity[k], b.angular_velocity[k]))
      ++bad;
  CHECK(bad == 0);
  REQUIRE(a.position_fine.size() == b.position_fine.size());
  bad = 0;
  for (std::size_t k = 0; k < a.position_fine.size(); ++k)
    bad += !same_bits(a.position_fine[k], b.position_fine[k]);
  CHECK(bad == 0);
  if (!with_contacts) return;
  REQUIRE(a.contacts.size() == b.contacts.size());
  bad = 0;
  for (std::size_t c = 0; c < a.contacts.size(); ++c)
    if (a.contacts.i[c] != b.contacts.i[c] || a.contacts.j[c] != b.contacts.j[c] ||
        !same_bits(a.contacts.tangential_force[c], b.contacts.tangential_force[c]) ||
        !same_bits(a.contacts.normal[c], b.contacts.normal[c]) ||
        bits(a.contacts.overlap[c]) != bits(b.contacts.overlap[c]))
      ++bad;
  CHECK(bad == 0);
}

// The message of the FileError that read_state(path) throws ("" if none).
inline std::string read_error(const std::string& path) {
  try {
    read_state(path);
  } catch (const FileError& e) {
    return e.what();
  }
  return "";
}

// The message of the InputError that fn() throws ("" if none).
inline std::string input_error(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Lines joined with '\n', each line replaceable by number (1-based) or dropped with "\x01".
inline std::string join_lines(std::vector<std::string> lines,
                       const std::vector<std::pair<int, std::string>>& edits) {
  for (const auto& [line, text] : edits) lines[line - 1] = text;
  std::string s;
  for (const std::string& l : lines)
    if (l != "\x01") s += l + '\n';
  return s;
}

struct BadCase {
  std::vector<std::pair<int, std::string>> edits;
  int line;             // expected line in the message
  std::string message;  // expected part of the message
};

inline void check_bad_cases(const TempDir& dir, const std::string& ext,
                     const std::vector<std::string>& base, const std::vector<BadCase>& cases,
                     int extra_line_count = 0) {
  int k = 0;
  for (const BadCase& c : cases) {
    const std::string path = dir.file("bad" + std::to_string(k++) + ext);
    std::string text = join_lines(base, c.edits);
    write_text(path, text);
    const std::string what = read_error(path);
    CAPTURE(text);
    CAPTURE(what);
    CHECK(what.find(path + ":" + std::to_string(c.line) + ": ") == 0);
    CHECK(what.find(c.message) != std::string::npos);
  }
}


}  // namespace granpack::test_io
