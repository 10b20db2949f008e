// granpack predict: the homogeneous-strain predictions of paper II section III.D
// (lib/predict/homogeneous_strain.hpp): z and P against Phi, or Phi and z against P, of a
// reference state whose distances are rescaled homogeneously; with --cycle, every level of
// a pressure cycle beside its prediction (shrinking from the lowest-pressure level on the
// way up, expansion from the highest-pressure level on the way down), as in the paper's
// Figs. 10-13.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/backbone.hpp"
#include "analysis/gap_coordination.hpp"
#include "commands.hpp"
#include "contact/static_forces.hpp"
#include "io/state_io.hpp"
#include "model/errors.hpp"
#include "predict/homogeneous_strain.hpp"
#include "protocol/cycle_run.hpp"

namespace granpack::cli {

namespace {

struct PredictArgs {
  std::string input, cycle, output;
  std::vector<double> phi, pressure;
  bool push = false, quiet = false;
  RattlerPushOptions push_options;
  HomogeneousStrainOptions options;
};

// The z^II configuration of a state: its rattlers pushed against the backbone.
Packing pushed_state(const Packing& p, const RattlerPushOptions& o) {
  const ContactForces f = compute_static_forces(p);
  return push_rattlers(p, find_backbone(p, f), o).packing;
}

// The pushed rattlers' contacts are exact to round-off: counted within z(h)'s tolerance.
HomogeneousStrainOptions pushed_options(const PredictArgs& a) {
  HomogeneousStrainOptions o = a.options;
  o.contact_tolerance = GapCoordinationOptions{}.contact_tolerance;
  return o;
}

// z^I(0) as the predictor counts it: 2 / n x the pairs that overlap.
double touching_z(const Packing& p) {
  return 2.0 * static_cast<double>(compute_static_forces(p).size()) / p.size();
}

// z^II(0) of a pushed state: gaps within z(h)'s contact tolerance count, as in the
// predictor of the pushed state (pushed_options).
double pushed_z(const Packing& p) {
  GapCoordinationOptions o;
  o.h_max = o.h_step = 1e-6;  // z(0) only
  return gap_coordination(p, o).z[0];
}

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// Targets given one by one: a row per Phi and per P.
void predict_targets(const PredictArgs& a, std::ostream& out) {
  const Packing ref = read_state(a.input);
  HomogeneousStrainPredictor pred(ref, a.options);
  std::unique_ptr<Packing> pushed;
  std::unique_ptr<HomogeneousStrainPredictor> pred2;
  if (a.push) {
    pushed = std::make_unique<Packing>(pushed_state(ref, a.push_options));
    pred2 = std::make_unique<HomogeneousStrainPredictor>(*pushed, pushed_options(a));
  }
  out << "target,phi,pressure,kappa,lambda,z,contacts,closed,opened,mean_normal_force"
      << (a.push ? ",zII" : "") << '\n';
  auto row = [&](const char* kind, const StrainPrediction& s, double zII) {
    out << kind << ',' << number(s.phi) << ',' << number(s.pressure) << ',' << number(s.kappa)
        << ',' << number(s.lambda) << ',' << number(s.z) << ',' << s.contacts << ',' << s.closed
        << ',' << s.opened << ',' << number(s.mean_normal_force);
    if (a.push) out << ',' << number(zII);
    out << '\n';
  };
  for (double phi : a.phi) row("phi", pred.at_phi(phi), a.push ? pred2->at_phi(phi).z : 0.0);
  for (double P : a.pressure)
    row("pressure", pred.at_pressure(P), a.push ? pred2->at_pressure(P).z : 0.0);
  if (!a.quiet)
    std::fprintf(stderr, "reference %s: Phi = %.6f, %zu targets\n", a.input.c_str(),
                 pred.reference_phi(), a.phi.size() + a.pressure.size());
}

// A cycle directory's table: rows as text, numbers read with the table's line in errors.
struct CycleTable {
  std::string dir, path;
  std::vector<std::vector<std::string>> rows;

  explicit CycleTable(const std::string& cycle_dir)
      : dir(cycle_dir), path(cycle_dir + "/cycle.csv"), rows(read_cycle_table(path)) {
    if (rows.empty()) throw InputError(path + ": no level in the table");
  }
  // Column `column` of row k (columns of docs/cycle.md: level, branch, pressure, kappa,
  // phi, z, ...).
  double value(std::size_t k, int column) const {
    try {
      return std::stod(rows[k].at(column));
    } catch (const std::exception&) {
      throw FileError(path, static_cast<long>(k) + 2,  // line k + 2 of the table
                      "column " + std::to_string(column + 1) + " is not a number");
    }
  }
  double pressure(std::size_t k) const { return value(k, 2); }
  std::string state(std::size_t k) const {
    const std::string& level = rows[k][0];
    return dir + "/states/level-" + std::string(3 - std::min<std::size_t>(3, level.size()), '0') +
           level + ".gps";
  }
};

// A reference level and its predictors (of z, and of z^II with --push).
struct Reference {
  std::size_t row = 0;
  Packing state, pushed;
  std::unique_ptr<HomogeneousStrainPredictor> z, zII;
};

std::unique_ptr<Reference> make_reference(const PredictArgs& a, const CycleTable& t, std::size_t k) {
  auto r = std::make_unique<Reference>();
  r->row = k;
  r->state = read_state(t.state(k));
  r->z = std::make_unique<HomogeneousStrainPredictor>(r->state, a.options);
  if (a.push) {
    r->pushed = pushed_state(r->state, a.push_options);
    r->zII = std::make_unique<HomogeneousStrainPredictor>(r->pushed, pushed_options(a));
  }
  return r;
}

// Level k measured, beside the prediction from `ref` at its Phi and at its P.
void predict_level(const PredictArgs& a, const CycleTable& t, std::size_t k, const Reference& ref,
                   std::ostream& out) {
  const auto& r = t.rows[k];
  const double P = t.pressure(k), z = t.value(k, 5);
  const Packing state = read_state(t.state(k));
  // The state's own Phi, not the table's rounded one: at the reference level the
  // prediction is then the state itself.
  const double phi = state.solid_fraction();
  const StrainPrediction at_phi = ref.z->at_phi(phi), at_p = ref.z->at_pressure(P);
  const double z0 = touching_z(state);
  out << r[0] << ',' << r[1] << ',' << number(P) << ',' << number(phi) << ',' << number(z) << ','
      << number(z0) << ',' << t.rows[ref.row][0] << ',' << number(at_phi.z) << ','
      << number(at_phi.pressure) << ',' << number(at_p.phi) << ',' << number(at_p.z);
  if (a.push)
    out << ',' << number(pushed_z(pushed_state(state, a.push_options))) << ','
        << number(ref.zII->at_phi(phi).z) << ',' << number(ref.zII->at_pressure(P).z);
  out << '\n';
  if (!a.quiet)
    std::fprintf(stderr,
                 "level %s (%zu of %zu) %s P %.3g Pa: z %.4f, predicted %.4f at Phi, %.4f at P\n",
                 r[0].c_str(), k + 1, t.rows.size(), r[1].c_str(), P, z0, at_phi.z, at_p.z);
}

// Every level of a cycle beside the prediction from the lowest-pressure level of the up
// branch (shrinking) or from the highest-pressure level of the table (expansion, for the
// down branch).
void predict_cycle(const PredictArgs& a, std::ostream& out) {
  const CycleTable t(a.cycle);
  const std::size_t n = t.rows.size();
  std::size_t low = n, top = 0;
  bool any_down = false;
  for (std::size_t k = 0; k < n; ++k) {
    if (t.rows[k][1] == "up" && (low == n || t.pressure(k) < t.pressure(low))) low = k;
    if (t.pressure(k) > t.pressure(top)) top = k;
    any_down |= t.rows[k][1] == "down";
  }
  if (low == n) throw InputError(t.path + ": no level on the up branch");
  const std::unique_ptr<Reference> up = make_reference(a, t, low);
  const std::unique_ptr<Reference> down = any_down ? make_reference(a, t, top) : nullptr;
  out << "level,branch,pressure,phi,z,zI0,reference_level,z_at_phi,pressure_at_phi,"
         "phi_at_pressure,z_at_pressure"
      << (a.push ? ",zII0,zII_at_phi,zII_at_pressure" : "") << '\n';
  for (std::size_t k = 0; k < n; ++k) predict_level(a, t, k, t.rows[k][1] == "up" ? *up : *down, out);
}

constexpr const char* kPredictHelp =
    "Homogeneous-strain predictions (paper II, section III.D): every distance of a "
    "reference state rescaled by (Phi_ref/Phi)^(1/3), grains unchanged; z = 2 N_c/n of the "
    "pairs that then overlap and P from their Hertz forces (eqs. 1, 5). Shrinking "
    "(Phi > Phi_ref) predicts compression from a low-pressure state, expansion "
    "(Phi < Phi_ref) decompression from a high-pressure one. Writes CSV: a row per "
    "--phi and --pressure target of REF, or with --cycle DIR a row per level of that "
    "cycle beside its prediction.";

void add_predict_options(CLI::App* sub, PredictArgs& a) {
  sub->add_option("input", a.input, "Reference state (.gps, .xyz, .data, .dump); not with --cycle")
      ->check(CLI::ExistingFile);
  sub->add_option("--phi", a.phi, "Solid fractions to predict at (z, P, contacts closed and opened)")
      ->delimiter(',')
      ->check(CLI::Range(1e-9, 0.999999));
  sub->add_option("--pressure,-p", a.pressure,
                  "Pressures to predict at, Pa (the Phi with that P, and z there)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  sub->add_option("--cycle", a.cycle,
                  "A cycle directory (granpack cycle --out DIR): every level's measured P, "
                  "Phi and z beside the prediction from the lowest-pressure level of the up "
                  "branch (shrinking) or from the highest-pressure level (expansion, for the "
                  "down branch), at the level's Phi and at its P")
      ->check(CLI::ExistingDirectory);
  CLI::Option* push = sub->add_flag(
      "--push", a.push,
      "Also predict z^II(0): the same rescaling of the state with its rattlers pushed "
      "against the backbone (analyze --zh); with --cycle, each level's z^II(0) too");
  sub->add_option("--push-seed", a.push_options.seed, "Seed of the random push directions")
      ->capture_default_str()
      ->needs(push);
  sub->add_option("-o,--output", a.output, "CSV file (default: standard output)");
  sub->add_flag("-q,--quiet", a.quiet, "No summary or progress lines on stderr");
}

// A reference state with --phi/--pressure targets, or --cycle alone.
void check_targets(const PredictArgs& a) {
  if (a.input.empty() && a.cycle.empty())
    throw InputError("predict: give a reference state, or --cycle DIR");
  if (!a.input.empty() && !a.cycle.empty())
    throw InputError("predict: give a reference state or --cycle DIR, not both");
  if (!a.input.empty() && a.phi.empty() && a.pressure.empty())
    throw InputError("predict " + a.input + ": give the targets, --phi and/or --pressure");
  if (!a.cycle.empty() && !(a.phi.empty() && a.pressure.empty()))
    throw InputError("predict --cycle: the targets are the cycle's levels (no --phi, --pressure)");
}

}  // namespace

Command add_predict(CLI::App& app) {
  auto args = std::make_shared<PredictArgs>();
  add_predict_options(app.add_subcommand("predict", kPredictHelp), *args);
  return [args]() {
    const PredictArgs& a = *args;
    check_targets(a);
    std::ostringstream text;
    if (a.cycle.empty())
      predict_targets(a, text);
    else
      predict_cycle(a, text);
    if (a.output.empty()) {
      std::cout << text.str();
    } else {
      std::ofstream out(a.output);
      out << text.str();
      out.close();
      if (!out) throw InputError("cannot write " + a.output);
    }
    return kExitOk;
  };
}

}  // namespace granpack::cli
