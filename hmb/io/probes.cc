#include "hmb/io/probes.h"

#include <Eigen/Dense>
#include <iomanip>
#include <limits>
#include <sstream>

#include "common/error.h"
#include "hmb/grid/metrics.h"
#include "hmb/parallel/abort.h"

namespace hmb::io {

namespace {

// Point in tetrahedron with a relative tolerance (barycentric coordinates >= -tol).
bool InTet(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
           const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  Eigen::Matrix3d M;
  M.col(0) = b - a;
  M.col(1) = c - a;
  M.col(2) = d - a;
  const double det = M.determinant();
  if (std::abs(det) < 1e-300) return false;
  const Eigen::Vector3d l = M.inverse() * (p - a);
  const double tol = 1e-10;
  return l.minCoeff() >= -tol && l.sum() <= 1.0 + tol;
}

// Hexahedron split into 6 tetrahedra around the 0-7 diagonal.
bool InHex(const Eigen::Vector3d& p, const grid::HexNodes& n) {
  static const int kTets[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7},
                                  {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
  for (const auto& t : kTets)
    if (InTet(p, n[static_cast<std::size_t>(t[0])], n[static_cast<std::size_t>(t[1])],
              n[static_cast<std::size_t>(t[2])], n[static_cast<std::size_t>(t[3])]))
      return true;
  return false;
}

}  // namespace

ProbeLocation LocatePoint(const grid::MultiBlockGrid& grid, const Eigen::Vector3d& p) {
  ProbeLocation best;
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& b : grid.blocks()) {
    const auto n = b.num_cells();
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          const Eigen::Vector3d c = grid::HexCentroid(grid::CellNodes(b, i, j, k));
          const double d = (c - p).squaredNorm();
          if (d < best_d) {
            best_d = d;
            best.block = b.id();
            best.cell = {i, j, k};
            best.cell_centre = c;
          }
        }
  }
  if (best.block < 0) return best;
  const auto& b = grid.block(best.block);
  bool inside = false;
  for (int e = -1; e < 6 && !inside; ++e) {
    grid::IntVect c = best.cell;
    if (e >= 0) c[e / 2] += (e % 2) ? 1 : -1;
    if (!b.cell_box().contains(c)) continue;
    inside = InHex(p, grid::CellNodes(b, c[0], c[1], c[2]));
  }
  if (!inside) best.block = -1;
  return best;
}

ProbeRecorder::ProbeRecorder(const std::string& csv_path, const grid::MultiBlockGrid& grid,
                             const parallel::BlockDistribution& dist, std::vector<ProbePoint> probes,
                             std::vector<ProbeQuantity> quantities, MPI_Comm comm)
    : path_(csv_path), probes_(std::move(probes)), quantities_(std::move(quantities)), comm_(comm) {
  MPI_Comm_rank(comm_, &rank_);
  std::string error;
  for (const auto& pr : probes_) {
    ProbeLocation loc = LocatePoint(grid, pr.position_m);
    if (loc.block < 0 && error.empty()) {
      std::ostringstream os;
      os << "probe '" << pr.name << "' at (" << pr.position_m.transpose()
         << ") m is outside the grid (no cell contains it)";
      error = os.str();
    }
    if (loc.block >= 0) loc.owner_rank = dist.owner(loc.block);
    locations_.push_back(loc);
  }
  if (rank_ == 0 && error.empty()) {
    out_.open(path_, std::ios::trunc);
    if (!out_) error = "probe file '" + path_ + "': cannot open for writing";
  }
  parallel::ThrowIfAnyRankFailed(comm_, error);
  if (rank_ == 0) {
    out_ << "# hmb probes: nearest-cell values (no interpolation)\n";
    out_ << std::setprecision(17);
    for (std::size_t p = 0; p < probes_.size(); ++p) {
      const auto& l = locations_[p];
      out_ << "# probe " << probes_[p].name << " x_m " << probes_[p].position_m.x() << " y_m "
           << probes_[p].position_m.y() << " z_m " << probes_[p].position_m.z() << " block "
           << l.block << " cell " << l.cell[0] << " " << l.cell[1] << " " << l.cell[2]
           << " cell_centre_m " << l.cell_centre.x() << " " << l.cell_centre.y() << " "
           << l.cell_centre.z() << "\n";
    }
    out_ << "time_s";
    for (const auto& pr : probes_)
      for (const auto& q : quantities_) out_ << "," << pr.name << "_" << q.name;
    out_ << "\n";
    out_.flush();
  }
}

void ProbeRecorder::Record(double time_s, const parallel::FieldSet& field) {
  std::vector<double> local(probes_.size() * quantities_.size(), 0.0);
  for (std::size_t p = 0; p < probes_.size(); ++p) {
    const auto& l = locations_[p];
    if (l.owner_rank != rank_) continue;
    const auto& bf = field.block(l.block);
    for (std::size_t q = 0; q < quantities_.size(); ++q)
      local[p * quantities_.size() + q] = bf(l.cell[0], l.cell[1], l.cell[2], quantities_[q].component);
  }
  last_values_.assign(local.size(), 0.0);
  // Exactly one rank contributes each value, the others 0.0: the sum is exact.
  MPI_Allreduce(local.data(), last_values_.data(), static_cast<int>(local.size()), MPI_DOUBLE,
                MPI_SUM, comm_);
  if (rank_ == 0) {
    out_ << time_s;
    for (double v : last_values_) out_ << "," << v;
    out_ << "\n";
    out_.flush();
  }
}

}  // namespace hmb::io
