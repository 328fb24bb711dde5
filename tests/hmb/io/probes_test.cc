// Probes: located in the right cell, nearest-cell values, same on any rank count; errors.
#include <mpi.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>

#include "common/error.h"
#include "hmb/grid/generators.h"
#include "hmb/grid/metrics.h"
#include "hmb/io/probes.h"
#include "hmb/parallel/partition.h"

using namespace hmb;

TEST_CASE("Probe time series: nearest-cell values from the owning rank", "[hmb][io][mpi]") {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  grid::BoxConfig c;
  c.num_cells = {8, 8, 4};
  const auto part = parallel::PartitionGrid(grid::MakeBox(c), size, 2);
  parallel::FieldSet f(part.grid, part.distribution, rank, 2);
  f.ForEachCell([&](int b, int i, int j, int k, double* v) {
    const auto x = grid::HexCentroid(grid::CellNodes(part.grid.block(b), i, j, k));
    v[0] = x.x() + 10 * x.y() + 100 * x.z();
    v[1] = -x.x();
  });
  const std::string path = "hmb_probes_np" + std::to_string(size) + ".csv";
  io::ProbeRecorder rec(path, part.grid, part.distribution,
                        {{"a", {0.30, 0.70, 0.10}}, {"b", {0.99, 0.01, 0.99}}},
                        {{"pressure_pa", 0}, {"u_m_per_s", 1}}, MPI_COMM_WORLD);
  rec.Record(0.0, f);
  rec.Record(0.1, f);
  // Probe a at (0.3, 0.7, 0.1): cell centre (0.3125, 0.6875, 0.125).
  CHECK(rec.last_values()[0] == Approx(0.3125 + 6.875 + 12.5).epsilon(1e-14));
  CHECK(rec.last_values()[1] == Approx(-0.3125).epsilon(1e-14));
  CHECK(rec.last_values()[3] == Approx(-0.9375).epsilon(1e-14));
  if (rank == 0) {
    std::ifstream in(path);
    std::string line, header;
    int data_lines = 0;
    while (std::getline(in, line)) {
      if (line.rfind("#", 0) == 0) continue;
      if (header.empty()) {
        header = line;
        continue;
      }
      ++data_lines;
    }
    CHECK(header == "time_s,a_pressure_pa,a_u_m_per_s,b_pressure_pa,b_u_m_per_s");
    CHECK(data_lines == 2);
    std::remove(path.c_str());
  }
  CHECK_THROWS_WITH(io::ProbeRecorder(path, part.grid, part.distribution, {{"out", {2.0, 0.5, 0.5}}},
                                      {{"pressure_pa", 0}}, MPI_COMM_WORLD),
                    Catch::Contains("probe 'out'") && Catch::Contains("outside the grid"));
}
