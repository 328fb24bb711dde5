// Plot3D whole multi-block grid files (the format structured-grid tools export):
//   nblocks
//   ni nj nk   (per block; 2D files: ni nj)
//   x(all nodes of block 1, i fastest) y(...) z(...)   then block 2, ...
// in three encodings: ASCII; Fortran unformatted (sequential records with 4-byte record
// markers: [nblocks] [dims of all blocks] [x y z of block 1] [block 2] ...); plain C binary
// (same numbers, no markers). Binary files may be little- or big-endian, single or double
// precision, and may carry an iblank array after z (read and ignored). 2D files (x, y only)
// are extruded into one cell of thickness span_2d in z.
#pragma once

#include <string>

#include "hmb/grid/multiblock_grid.h"

namespace hmb::io {

enum class Plot3dEncoding { kAscii, kFortranUnformatted, kCBinary };

struct Plot3dWriteOptions {
  Plot3dEncoding encoding{Plot3dEncoding::kFortranUnformatted};
  bool double_precision{true};
};

struct Plot3dReadOptions {
  double span_2d{1.0};  ///< z thickness of a 2D file's single cell layer [m].
};

/// What the reader found (for logs and tests).
struct Plot3dFileInfo {
  Plot3dEncoding encoding{Plot3dEncoding::kAscii};
  bool double_precision{true};
  bool big_endian{false};
  bool two_dimensional{false};
  bool iblank{false};
};

/// Writes the grid's nodes (3D); boundary conditions and connectivity are not part of
/// Plot3D (see grid::WriteConnectivityFile). Written atomically (temporary + rename).
void WritePlot3d(const std::string& path, const grid::MultiBlockGrid& grid,
                 const Plot3dWriteOptions& options = {});

/// Reads a Plot3D multi-block grid, auto-detecting the encoding, precision, endianness,
/// 2D/3D and iblank. Blocks get ids 0..n-1 in file order and BcType::kUnassigned faces
/// (call grid::FindConnectivity / ReadConnectivityFile and set boundary conditions).
/// Throws common::InputError naming the file, the block, what was expected and what was found
/// (truncated file, non-positive dimensions, record-marker mismatch, trailing data).
grid::MultiBlockGrid ReadPlot3d(const std::string& path, const Plot3dReadOptions& options = {},
                                Plot3dFileInfo* info = nullptr);

}  // namespace hmb::io
