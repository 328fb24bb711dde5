// VTK multi-block output: files exist, reference each other, contain the arrays; written
// atomically (no temporaries left).
#include <mpi.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "hmb/grid/generators.h"
#include "hmb/io/vtk_writer.h"
#include "hmb/parallel/partition.h"

using namespace hmb;

TEST_CASE("VTK .vtm of .vts: one file per block, arrays with units", "[hmb][io][mpi]") {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  grid::BoxConfig c;
  c.num_cells = {8, 4, 4};
  const auto part = parallel::PartitionGrid(grid::MakeBox(c), size, 2);
  parallel::FieldSet f(part.grid, part.distribution, rank, 5);
  f.SetAll(1.5);
  const std::string dir = "hmb_vtk_test_np" + std::to_string(size);
  const std::string vtm = io::WriteVtkMultiBlock(
      dir, "flow", part.grid, part.distribution,
      {{"density_kg_per_m3", &f, 0, 1}, {"velocity_m_per_s", &f, 1, 3}, {"pressure_pa", &f, 4, 1}},
      MPI_COMM_WORLD, 0.5);
  MPI_Barrier(MPI_COMM_WORLD);
  std::ifstream in(vtm);
  std::stringstream ss;
  ss << in.rdbuf();
  for (int b = 0; b < part.grid.num_blocks(); ++b) {
    const std::string rel = "flow/block_" + std::to_string(b) + ".vts";
    CHECK(ss.str().find(rel) != std::string::npos);
    const auto p = std::filesystem::path(dir) / rel;
    REQUIRE(std::filesystem::exists(p));
    std::ifstream v(p, std::ios::binary);
    std::string head(400, '\0');
    v.read(head.data(), 400);
    CHECK(head.find("Name=\"density_kg_per_m3\"") != std::string::npos);
    // Size: header + (1+3+1) cell arrays + points, raw appended with UInt64 lengths.
    const auto& blk = part.grid.block(b);
    const auto bytes = std::filesystem::file_size(p);
    CHECK(bytes > static_cast<std::uintmax_t>(8 * 5 * blk.cell_count() + 24 * blk.nodes().size()));
  }
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    CHECK(e.path().string().find(".tmp.") == std::string::npos);
  CHECK_THROWS_WITH(io::WriteVtkMultiBlock(dir, "bad", part.grid, part.distribution,
                                           {{"velocity_m_per_s", &f, 3, 3}}, MPI_COMM_WORLD),
                    Catch::Contains("components [3, 6) outside the field's 5"));
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) std::filesystem::remove_all(dir);
}
