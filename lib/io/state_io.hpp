#pragma once
// Reading and writing packings by file name; the format follows the extension:
//   .xyz, .extxyz (any case)   extended XYZ (io/xyz_state.hpp): no contact history
//   .data, .lmpdata            LAMMPS data file, units si, atom_style sphere
//                              (io/lammps_data.hpp): no contact history
//   .dump, .lammpstrj,         LAMMPS dump, units si (io/lammps_dump.hpp): the last frame
//   .lammpsdump                is read; no contact history, no material but the density
//   .vtu (any case)            ParaView, written only: the grains and STEM-contacts.vtu
//                              (io/vtu_writer.hpp)
//   anything else              native granpack state (io/native_state.hpp): exact
#include <string>

#include "model/packing.hpp"

namespace granpack {

enum class StateFormat { kNative, kExtendedXyz, kLammpsData, kLammpsDump };

// The format read_state / write_state use for `path` (decided by its extension only).
StateFormat state_format_for_path(const std::string& path);

// Reads a packing. Throws InputError "cannot open PATH: reason" when the file cannot be
// opened, FileError "PATH:LINE: what" on malformed content, FileError "PATH: what" when
// the packing fails Packing::validate().
Packing read_state(const std::string& path);

// Writes a packing atomically, after Packing::validate() (a state that fails it, e.g.
// non-finite after a numerical failure, throws InputError "cannot write PATH: ..." and
// PATH keeps what it held): the text goes to PATH.tmp.<pid> in the same directory,
// is flushed and synced, and is renamed over PATH only when every write succeeded. On
// failure the temporary is removed, any previous PATH is left untouched, and InputError
// "cannot write PATH: reason" is thrown.
void write_state(const Packing& packing, const std::string& path);

// Writes `text` to `path` the same way (temporary in the same directory, synced, renamed):
// a reader sees the old file or the whole new one, also after a crash or a power cut.
// /dev/null, /dev/stdout and /dev/stderr are written in place; any other PATH that exists
// and is not a regular file (FIFO, socket, device, directory) is refused with InputError
// naming what it is: the rename would replace the node.
void write_text_atomic(const std::string& path, const std::string& text);

}  // namespace granpack
