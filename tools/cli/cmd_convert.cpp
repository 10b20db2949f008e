// granpack convert: a state from one file format to another (native .gps, extended XYZ,
// LAMMPS data and dump), with the material and pressure set where the input lacks them.
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "io/state_io.hpp"
#include "model/errors.hpp"
#include "model/tiling.hpp"

namespace granpack::cli {

namespace {
struct ConvertArgs {
  std::string input, output;
  // < 0: keep the input's value.
  double young = -1.0, poisson = -1.0, mu = -1.0, density = -1.0, damping = -1.0;
  double pressure = -1.0;
  int tile = 1;
  bool quiet = false;
};

const char* format_name(StateFormat f) {
  switch (f) {
    case StateFormat::kExtendedXyz: return "extended XYZ";
    case StateFormat::kLammpsData: return "LAMMPS data";
    case StateFormat::kLammpsDump: return "LAMMPS dump";
    case StateFormat::kNative: break;
  }
  return "granpack native";
}
}  // namespace

Command add_convert(CLI::App& app) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* sub = app.add_subcommand(
      "convert",
      "Convert a state between formats, chosen by extension: .gps (native, exact, with the "
      "contact history), .xyz/.extxyz (extended XYZ: OVITO, ASE), .data/.lmpdata (LAMMPS data "
      "file, units si, atom_style sphere: read_data / write_data), .dump/.lammpstrj/"
      ".lammpsdump (LAMMPS dump custom, units si; the last frame is read), .vtu (ParaView, written "
      "only: STEM.vtu the grains, STEM-contacts.vtu the contact network). Only the native "
      "format keeps the contact history; a LAMMPS dump keeps no material but the density. "
      "The options set what the input lacks (or override it).");
  sub->add_option("input", args->input, "State file to read")->required()->check(CLI::ExistingFile);
  sub->add_option("output", args->output, "State file to write (written atomically)")->required();
  sub->add_option("--young", args->young, "Young's modulus E, Pa (paper: 70e9)")->check(CLI::PositiveNumber);
  sub->add_option("--poisson", args->poisson, "Poisson's ratio nu (paper: 0.3)")->check(CLI::Range(0.0, 0.5));
  sub->add_option("--mu", args->mu, "Friction coefficient mu (paper: 0.3)")->check(CLI::NonNegativeNumber);
  sub->add_option("--density", args->density, "Grain density, kg/m^3 (paper: 2500)")->check(CLI::PositiveNumber);
  sub->add_option("--damping", args->damping, "Normal damping zeta, fraction of critical (paper: 0.98)")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--pressure,-p", args->pressure, "Target pressure P recorded with the state, Pa")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--tile", args->tile,
                  "Repeat the periodic cell K x K x K times (K^3 n grains, the contact "
                  "history carried to every copy; model/tiling.hpp)")
      ->capture_default_str()->check(CLI::Range(1, 64));
  sub->add_flag("-q,--quiet", args->quiet, "No summary line on stderr");
  return [args] {
    Packing p = read_state(args->input);
    if (args->tile > 1) p = tile_packing(p, args->tile);
    if (args->young >= 0.0) p.material.young = args->young;
    if (args->poisson >= 0.0) p.material.poisson = args->poisson;
    if (args->mu >= 0.0) p.material.friction = args->mu;
    if (args->density >= 0.0) p.material.density = args->density;
    if (args->damping >= 0.0) p.material.damping = args->damping;
    if (args->pressure >= 0.0) p.pressure = args->pressure;
    try {
      p.material.validate();
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("convert: ") + e.what());
    }
    write_state(p, args->output);
    if (!args->quiet) {
      const StateFormat out = state_format_for_path(args->output);
      std::fprintf(stderr, "convert: %d grains: %s (%s) -> %s (%s)%s\n", p.size(),
                   args->input.c_str(), format_name(state_format_for_path(args->input)),
                   args->output.c_str(), format_name(out),
                   out != StateFormat::kNative && p.contacts.size() > 0
                       ? (", the tangential history of " + std::to_string(p.contacts.size()) +
                          " contacts dropped (only .gps keeps it)").c_str()
                       : "");
    }
    return kExitOk;
  };
}

}  // namespace granpack::cli
