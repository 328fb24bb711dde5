// Probe time series: values of cell fields at fixed points, appended to a CSV file.
//
// Each probe point is located once (constructor, collective): the cell whose centroid is
// nearest to the point, over all blocks of all ranks (ties: lowest block id, then lowest
// cell offset); the point must lie inside that cell or one of its face neighbours'
// hexahedra (checked by tetrahedral decomposition), else it is outside the grid and an
// error. The value recorded is the NEAREST-CELL value (first-order, no interpolation): it is
// exactly a stored value, reproducible on any number of ranks.
//
// CSV: comment lines "# probe <name> x_m y_m z_m block i j k cell_centre_x_m ..." then a
// header "time_s,<probe>_<array>,..." and one line per Record call (rank 0 writes, flushes).
#pragma once

#include <mpi.h>

#include <Eigen/Core>
#include <fstream>
#include <string>
#include <vector>

#include "hmb/grid/multiblock_grid.h"
#include "hmb/parallel/block_distribution.h"
#include "hmb/parallel/field_set.h"

namespace hmb::io {

struct ProbePoint {
  std::string name;   ///< No commas or spaces.
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};
};

/// A recorded quantity: one component of a FieldSet, with its name including the unit.
struct ProbeQuantity {
  std::string name;  ///< e.g. "pressure_pa".
  int component{0};
};

struct ProbeLocation {
  int block{-1};
  grid::IntVect cell{0, 0, 0};
  Eigen::Vector3d cell_centre{Eigen::Vector3d::Zero()};
  int owner_rank{-1};
};

class ProbeRecorder {
 public:
  /// Collective. Locates the probes; rank 0 creates (truncates) csv_path and writes the
  /// header. Throws common::InputError on all ranks for a probe outside the grid.
  ProbeRecorder(const std::string& csv_path, const grid::MultiBlockGrid& grid,
                const parallel::BlockDistribution& dist, std::vector<ProbePoint> probes,
                std::vector<ProbeQuantity> quantities, MPI_Comm comm);

  /// Collective. Appends "time, values..." (values from the owning ranks).
  void Record(double time_s, const parallel::FieldSet& field);
  /// Values of the last Record call (on every rank), probe-major.
  const std::vector<double>& last_values() const { return last_values_; }
  const std::vector<ProbeLocation>& locations() const { return locations_; }

 private:
  std::string path_;
  std::vector<ProbePoint> probes_;
  std::vector<ProbeQuantity> quantities_;
  std::vector<ProbeLocation> locations_;
  std::vector<double> last_values_;
  MPI_Comm comm_;
  int rank_{0};
  std::ofstream out_;
};

/// Locates a point (collective-free, whole grid): nearest cell centroid as above; returns
/// block -1 if the point is outside the grid.
ProbeLocation LocatePoint(const grid::MultiBlockGrid& grid, const Eigen::Vector3d& p);

}  // namespace hmb::io
