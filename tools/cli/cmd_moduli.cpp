// granpack moduli: the elastic tensor of an equilibrium state by static condensation of
// its contact-network stiffness, with the stability certificate (solvers/moduli).
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "field_options.hpp"
#include "io/state_io.hpp"
#include "model/errors.hpp"
#include "moduli/elastic_moduli.hpp"
#include "protocol/result_json.hpp"

namespace granpack::cli {

namespace {
struct ModuliArgs {
  std::string input;
  bool json = false;
  ModuliOptions options;
};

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
    const std::string warning = not_in_equilibrium_warning(m.residual);
    if (!warning.empty()) std::fprintf(stderr, "granpack moduli: warning: %s\n", warning.c_str());
    if (args->json)
      std::cout << moduli_result_json(m, o.contacts).dump(2) << std::endl;
    else
      print_text(m, to_string(o.contacts));
    return m.rigid ? kExitOk : kExitNotConverged;
  };
}

}  // namespace granpack::cli
