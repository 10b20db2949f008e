// granpack moduli: the elastic tensor of an equilibrium state by static condensation of
// its contact-network stiffness, with the stability certificate (solvers/moduli).
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "field_options.hpp"
#include "io/state_io.hpp"
#include "model/errors.hpp"
#include "moduli/elastic_moduli.hpp"

namespace granpack::cli {

namespace {
struct ModuliArgs {
  std::string input;
  bool json = false;
  ModuliOptions options;
};

// The paper's criterion eps_F = 1e-4 (section III.A) on every residual.
void warn_if_not_in_equilibrium(const EquilibriumReport& r) {
  constexpr double eps = 1e-4;
  if (r.max_force_residual < eps && r.max_moment_residual < eps && r.stress_error < eps) return;
  std::fprintf(stderr,
               "granpack moduli: warning: the state is not in equilibrium (force residual %.3g P a^2, "
               "moment residual %.3g P a^3, stress error %.3g; criterion %.0e): the tensor is the "
               "tangent at a state that is not balanced (relax it first)\n",
               r.max_force_residual, r.max_moment_residual, r.stress_error, eps);
}

nlohmann::json to_json(const ElasticModuli& m, const std::string& contacts) {
  nlohmann::json j;
  j["rigid"] = m.rigid;
  j["message"] = m.message;
  j["contacts"] = contacts;
  nlohmann::json C = nlohmann::json::array();
  for (int r = 0; r < 6; ++r) {
    std::vector<double> row(6);
    for (int c = 0; c < 6; ++c) row[c] = m.stiffness(r, c);
    C.push_back(row);
  }
  j["stiffness_tensor"] = m.rigid ? C : nlohmann::json();
  j["bulk_modulus"] = m.rigid ? nlohmann::json(m.bulk) : nlohmann::json();
  j["shear_modulus"] = m.rigid ? nlohmann::json(m.shear) : nlohmann::json();
  j["bulk_modulus_voigt"] = m.bulk_voigt;
  j["shear_modulus_voigt"] = m.shear_voigt;
  j["positive_definite"] = m.positive_definite;
  j["lowest_eigenvalues"] = m.eigenvalues;
  j["mean_contact_stiffness"] = m.mean_contact_stiffness;
  j["rattlers"] = m.rattlers;
  j["contacts_touching"] = m.contacts;
  j["unknowns"] = m.unknowns;
  j["trivial_mechanisms"] = m.trivial_mechanisms;
  j["residual"] = {{"force", m.residual.max_force_residual},
                   {"moment", m.residual.max_moment_residual},
                   {"stress", m.residual.stress_error}};
  j["seconds"] = {{"assembly", m.assembly_seconds},
                  {"factorization", m.factorization_seconds},
                  {"solves", m.solve_seconds},
                  {"eigenvalues", m.eigen_seconds}};
  return j;
}

void print_text(const ElasticModuli& m, const std::string& contacts) {
  std::printf("contacts: %s; %d touching, %d rattlers, %d unknowns, %d two-contact grains' free "
              "rotations stiffened\n", contacts.c_str(), m.contacts, m.rattlers, m.unknowns,
              m.trivial_mechanisms);
  if (!m.rigid) std::printf("%s\n", m.message.c_str());
  if (m.rigid) {
    std::printf("stiffness tensor C, Pa (Voigt xx yy zz yz xz xy; d sigma = C d eps, engineering shears):\n");
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 6; ++c) std::printf(" %13.6e", m.stiffness(r, c));
      std::printf("\n");
    }
    std::printf("bulk modulus K = %.6e Pa, shear modulus G = %.6e Pa\n", m.bulk, m.shear);
  }
  std::printf("affine (Voigt) K_V = %.6e Pa, G_V = %.6e Pa\n", m.bulk_voigt, m.shear_voigt);
  std::printf("stability: backbone stiffness %s positive definite; lowest eigenvalues / <K_N>:",
              m.positive_definite ? "is" : "is NOT");
  for (double e : m.eigenvalues) std::printf(" %.4g", e / m.mean_contact_stiffness);
  std::printf("\ntime: assembly %.3f s, factorisation %.3f s, 6 solves %.3f s, eigenvalues %.3f s\n",
              m.assembly_seconds, m.factorization_seconds, m.solve_seconds, m.eigen_seconds);
}
}  // namespace

Command add_moduli(CLI::App& app) {
  auto args = std::make_shared<ModuliArgs>();
  CLI::App* sub = app.add_subcommand(
      "moduli",
      "Elastic tensor of an equilibrium state (Voigt 6x6, Pa) by static condensation of the "
      "contact network's stiffness (paper III), bulk and shear moduli and their affine Voigt "
      "values, and a stability certificate: the lowest eigenvalues of the backbone stiffness "
      "(translations removed). Exits 0 when the state is rigid, 3 when it is not.");
  sub->add_option("input", args->input, "State file (.gps keeps the contact history: friction)")
      ->required()->check(CLI::ExistingFile);
  add_fields(sub, args->options);  // --contacts, --eigenvalues, --rattler-threshold, ...
  sub->add_flag("--json", args->json, "Print the result as JSON");
  return [args]() {
    const ModuliOptions& o = args->options;
    o.validate();
    const Packing p = read_state(args->input);
    const ElasticModuli m = elastic_moduli(p, o);
    warn_if_not_in_equilibrium(m.residual);
    const std::string contacts = to_string(o.contacts);
    if (args->json)
      std::cout << to_json(m, contacts).dump(2) << std::endl;
    else
      print_text(m, contacts);
    return m.rigid ? kExitOk : kExitNotConverged;
  };
}

}  // namespace granpack::cli
