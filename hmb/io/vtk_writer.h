// VTK XML multi-block output for ParaView: one StructuredGrid file (.vts) per block, written
// by the rank that owns the block, and a .vtm index written by rank 0 that references them.
// Points are the block's nodes; cell data are the interior cells of FieldSet components.
// Every file is written atomically (temporary + rename); the .vtm is written last, after all
// ranks report success, so a .vtm never references a missing .vts.
//
// Array names carry their unit (SI or not): "density_kg_per_m3", "velocity_m_per_s",
// "pressure_pa", "mach_number" (dimensionless quantities say what they are). Binary data are
// raw appended (little-endian Float64, UInt64 headers).
#pragma once

#include <mpi.h>

#include <string>
#include <vector>

#include "hmb/grid/multiblock_grid.h"
#include "hmb/parallel/block_distribution.h"
#include "hmb/parallel/field_set.h"

namespace hmb::io {

/// One cell-data array: components [first_component, first_component + num_components) of a
/// FieldSet (num_components 1 for a scalar, 3 for a vector).
struct VtkCellArray {
  std::string name;  ///< With unit, e.g. "density_kg_per_m3".
  const parallel::FieldSet* field{nullptr};
  int first_component{0};
  int num_components{1};
};

/// Writes <directory>/<basename>.vtm and <directory>/<basename>/block_<id>.vts. Collective
/// over comm; the directory is created if needed. `time` goes into the files' TimeValue [s].
/// Throws common::InputError on every rank if any rank failed (bad array, unwritable file).
/// Returns the path of the .vtm.
std::string WriteVtkMultiBlock(const std::string& directory, const std::string& basename,
                               const grid::MultiBlockGrid& grid,
                               const parallel::BlockDistribution& dist,
                               const std::vector<VtkCellArray>& arrays, MPI_Comm comm,
                               double time = 0.0);

}  // namespace hmb::io
