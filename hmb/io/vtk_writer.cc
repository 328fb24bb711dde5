#include "hmb/io/vtk_writer.h"

#include <cstdint>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "common/error.h"
#include "common/file_io.h"
#include "hmb/parallel/abort.h"

namespace hmb::io {

namespace {

void WriteVts(const std::string& path, const grid::Block& b, const parallel::BlockDistribution&,
              const std::vector<VtkCellArray>& arrays, double time) {
  const grid::IntVect n = b.num_cells();
  const std::string extent = "0 " + std::to_string(n[0]) + " 0 " + std::to_string(n[1]) + " 0 " +
                             std::to_string(n[2]);
  const std::uint64_t ncell = static_cast<std::uint64_t>(b.cell_count());
  const std::uint64_t npts = b.nodes().size();
  common::AtomicFile f(path);
  auto& out = f.stream();
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"StructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n"
      << "<StructuredGrid WholeExtent=\"" << extent << "\">\n"
      << "<FieldData><DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
         "format=\"ascii\">"
      << std::setprecision(17) << time << "</DataArray></FieldData>\n"
      << "<Piece Extent=\"" << extent << "\">\n<CellData>\n";
  std::uint64_t offset = 0;
  for (const auto& a : arrays) {
    out << "<DataArray type=\"Float64\" Name=\"" << a.name << "\" NumberOfComponents=\""
        << a.num_components << "\" format=\"appended\" offset=\"" << offset << "\"/>\n";
    offset += 8 + ncell * static_cast<std::uint64_t>(a.num_components) * 8;
  }
  out << "</CellData>\n<Points>\n<DataArray type=\"Float64\" Name=\"Points\" "
         "NumberOfComponents=\"3\" format=\"appended\" offset=\""
      << offset << "\"/>\n</Points>\n</Piece>\n</StructuredGrid>\n<AppendedData encoding=\"raw\">\n_";
  for (const auto& a : arrays) {
    const parallel::BlockField& bf = a.field->block(b.id());
    const std::uint64_t bytes = ncell * static_cast<std::uint64_t>(a.num_components) * 8;
    out.write(reinterpret_cast<const char*>(&bytes), 8);
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i)
          out.write(reinterpret_cast<const char*>(bf.cell(i, j, k) + a.first_component),
                    static_cast<std::streamsize>(8 * a.num_components));
  }
  const std::uint64_t pbytes = npts * 24;
  out.write(reinterpret_cast<const char*>(&pbytes), 8);
  for (const auto& p : b.nodes()) out.write(reinterpret_cast<const char*>(p.data()), 24);
  out << "\n</AppendedData>\n</VTKFile>\n";
  f.Commit();
}

}  // namespace

std::string WriteVtkMultiBlock(const std::string& directory, const std::string& basename,
                               const grid::MultiBlockGrid& grid,
                               const parallel::BlockDistribution& dist,
                               const std::vector<VtkCellArray>& arrays, MPI_Comm comm,
                               double time) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::string error;
  // Validate locally, then agree (every rank throws together).
  for (const auto& a : arrays) {
    if (a.name.empty() || a.name.find_first_of(" \"<>&") != std::string::npos)
      error = "VTK output: bad array name '" + a.name + "' (no spaces or XML characters)";
    else if (!a.field)
      error = "VTK output: array '" + a.name + "' has no field";
    else if (a.first_component < 0 || a.num_components < 1 ||
             a.first_component + a.num_components > a.field->ncomp())
      error = "VTK output: array '" + a.name + "' components [" + std::to_string(a.first_component) +
              ", " + std::to_string(a.first_component + a.num_components) +
              ") outside the field's " + std::to_string(a.field->ncomp());
    else
      for (int b : dist.BlocksOfRank(rank))
        if (!a.field->has_block(b))
          error = "VTK output: array '" + a.name + "' has no data for block " + std::to_string(b) +
                  " on rank " + std::to_string(rank);
  }
  parallel::ThrowIfAnyRankFailed(comm, error);
  const std::filesystem::path dir(directory);
  const std::filesystem::path sub = dir / basename;
  try {
    if (rank == 0) std::filesystem::create_directories(sub);
  } catch (const std::exception& e) {
    error = std::string("VTK output: cannot create '") + sub.string() + "': " + e.what();
  }
  parallel::ThrowIfAnyRankFailed(comm, error);
  try {
    for (int b : dist.BlocksOfRank(rank))
      WriteVts((sub / ("block_" + std::to_string(b) + ".vts")).string(), grid.block(b), dist,
               arrays, time);
  } catch (const std::exception& e) {
    error = e.what();
  }
  parallel::ThrowIfAnyRankFailed(comm, error);
  const std::string vtm = (dir / (basename + ".vtm")).string();
  if (rank == 0) {
    try {
      common::AtomicFile f(vtm);
      auto& out = f.stream();
      out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"vtkMultiBlockDataSet\" version=\"1.0\" "
             "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<vtkMultiBlockDataSet>\n";
      for (const auto& b : grid.blocks())
        out << "  <DataSet index=\"" << b.id() << "\" name=\"block_" << b.id() << "\" file=\""
            << basename << "/block_" << b.id() << ".vts\"/>\n";
      out << "</vtkMultiBlockDataSet>\n</VTKFile>\n";
      f.Commit();
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  parallel::ThrowIfAnyRankFailed(comm, error);
  return vtm;
}

}  // namespace hmb::io
