// granpack convert: a state from one file format to another (native .gps, extended XYZ,
// LAMMPS data and dump), with the material and pressure set where the input lacks them.
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "field_options.hpp"
#include "io/state_io.hpp"
#include "model/errors.hpp"
#include "model/tiling.hpp"

namespace granpack::cli {

namespace {
struct ConvertArgs {
  std::string input, output;
  Material material;       // the options given override the input's
  double pressure = -1.0;  // < 0: keep the input's value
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
  add_overriding_fields(sub, args->material, {"elastic_limit"});
  sub->add_option("--pressure,-p", args->pressure, "Target pressure P recorded with the state, Pa")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--tile", args->tile,
                  "Repeat the periodic cell K x K x K times (K^3 n grains, the contact "
                  "history carried to every copy; model/tiling.hpp)")
      ->capture_default_str()->check(CLI::Range(1, 64));
  sub->add_flag("-q,--quiet", args->quiet, "No summary line on stderr");
  return [args, sub] {
    Packing p = read_state(args->input);
    if (args->tile > 1) p = tile_packing(p, args->tile);
    override_given_fields(*sub, args->material, p.material);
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
