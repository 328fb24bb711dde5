// Connectivity from coincident faces (all orientations), connectivity file round trip,
// validation errors by message.
#include <catch2/catch.hpp>
#include <cstdio>
#include <set>

#include "common/error.h"
#include "hmb/grid/generators.h"
#include "hmb/grid/metrics.h"
#include "hmb/grid/multiblock_grid.h"

using namespace hmb::grid;

namespace {
// Every connected patch maps its nodes onto coincident nodes of the neighbour.
void CheckConnectionsGeometric(const MultiBlockGrid& g) {
  for (const Block& b : g.blocks())
    for (const FacePatch& p : b.patches()) {
      if (!p.is_connected()) continue;
      const Connection& c = *p.connection;
      const Block& nb = g.block(c.neighbor_block);
      for (int k = p.nodes.lo(2); k <= p.nodes.hi(2); ++k)
        for (int j = p.nodes.lo(1); j <= p.nodes.hi(1); ++j)
          for (int i = p.nodes.lo(0); i <= p.nodes.hi(0); ++i) {
            const IntVect m = c.transform.MapNode({i, j, k});
            REQUIRE(nb.node_box().contains(m));
            CHECK((nb.node(m) - b.node(i, j, k) - c.translation).norm() < 1e-12);
          }
    }
}
int CountConnected(const MultiBlockGrid& g) {
  int n = 0;
  for (const Block& b : g.blocks())
    for (const FacePatch& p : b.patches()) n += p.is_connected();
  return n;
}
}  // namespace

TEST_CASE("Split box: internal faces found, symmetric, geometrically exact", "[hmb][grid]") {
  BoxConfig c;
  c.num_cells = {8, 6, 4};
  const MultiBlockGrid g = MakeMultiBlockBox(c, {2, 3, 2}, 0.2);
  // 12 blocks; internal faces: (1*3*2) + (2*2*2) + (2*3*1) = 6 + 8 + 6 = 20 pairs.
  CHECK(CountConnected(g) == 40);
  CheckConnectionsGeometric(g);
  ValidationOptions vo;
  vo.ghost_width = 2;
  CHECK_NOTHROW(ValidateGrid(g, vo));
}

TEST_CASE("Connectivity found in all orientations of rotated blocks", "[hmb][grid]") {
  BoxConfig c;
  c.num_cells = {6, 6, 6};
  // 3x3x3 = 27 blocks, each reoriented by one of the 24 proper rotations: every relative face
  // orientation (8 per face pair) occurs.
  const MultiBlockGrid g = MakeMultiBlockBox(c, {3, 3, 3}, 0.15, true);
  CHECK(CountConnected(g) == 2 * 54);
  CheckConnectionsGeometric(g);
  ValidationOptions vo;
  vo.ghost_width = 2;
  CHECK_NOTHROW(ValidateGrid(g, vo));
}

TEST_CASE("Two blocks: the face connection is found in all 8 orientations", "[hmb][grid]") {
  // Block A: [0,1]^3 (3x4x5 cells). Block B: [1,2]x[0,1]^2 with its index space reoriented by
  // each of the 24 proper rotations; over these, B's IMin-side face meets A's IMax face in all
  // 8 in-plane orientations (2 axis swaps x 4 flips).
  const IntVect n{3, 4, 5};
  auto make = [&](double x0, const IntVect& perm, const IntVect& sign) {
    IntVect m{};
    for (int d = 0; d < 3; ++d) m[perm[d]] = n[d];
    std::vector<Eigen::Vector3d> nodes(static_cast<std::size_t>((m[0] + 1) * (m[1] + 1) * (m[2] + 1)));
    Block b(0, m, nodes);
    for (int k = 0; k <= n[2]; ++k)
      for (int j = 0; j <= n[1]; ++j)
        for (int i = 0; i <= n[0]; ++i) {
          const IntVect p{i, j, k};
          IntVect q{};
          for (int d = 0; d < 3; ++d) q[perm[d]] = sign[d] > 0 ? p[d] : n[d] - p[d];
          // Slightly curved, so that a wrong orientation cannot match by symmetry.
          const double x = x0 + double(i) / n[0], y = double(j) / n[1], z = double(k) / n[2];
          b.node(q[0], q[1], q[2]) = Eigen::Vector3d(x + 0.05 * y * y, y + 0.03 * z, z + 0.02 * y * z);
        }
    for (int f = 0; f < kNumFaces; ++f) b.SetFaceBc(static_cast<Face>(f), {BcType::kFarField, ""});
    return b;
  };
  const IntVect perms[6] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {1, 0, 2}, {2, 1, 0}};
  std::set<std::array<int, 3>> seen;
  int tried = 0;
  for (int p = 0; p < 6; ++p)
    for (int s = 0; s < 8; ++s) {
      const IntVect sg{(s & 1) ? -1 : 1, (s & 2) ? -1 : 1, (s & 4) ? -1 : 1};
      if ((p < 3 ? 1 : -1) * sg[0] * sg[1] * sg[2] != 1) continue;  // keep cells right-handed
      MultiBlockGrid g;
      g.AddBlock(make(0.0, {0, 1, 2}, {1, 1, 1}));
      g.AddBlock(make(1.0, perms[p], sg));
      ++tried;
      REQUIRE(FindConnectivity(g) == 1);
      CheckConnectionsGeometric(g);
      CHECK_NOTHROW(ValidateGrid(g));
      const Block& a = g.block(0);
      const FacePatch& fp = a.patches()[static_cast<std::size_t>(a.PatchesOfFace(Face::kIMax)[0])];
      REQUIRE(fp.is_connected());
      const auto& T = fp.connection->transform;
      seen.insert({T.perm[1] > T.perm[2] ? 1 : 0, T.sign[1], T.sign[2]});
    }
  CHECK(tried == 24);
  CHECK(seen.size() == 8u);
}

TEST_CASE("Periodic box and cylinder O-grid self-connection", "[hmb][grid]") {
  BoxConfig c;
  c.num_cells = {4, 4, 4};
  c.periodic = {true, false, true};
  const MultiBlockGrid g = MakeMultiBlockBox(c, {2, 1, 1});
  CHECK(CountConnected(g) == 2 * (1 + 1 + 2));  // internal, x-periodic, z-periodic per block
  CheckConnectionsGeometric(g);
  CHECK_NOTHROW(ValidateGrid(g));
  const MultiBlockGrid o = MakeCylinderOGrid({});
  const Block& b = o.block(0);
  const auto imin = b.patches()[static_cast<std::size_t>(b.PatchesOfFace(Face::kIMin)[0])];
  REQUIRE(imin.is_connected());
  CHECK(imin.connection->neighbor_block == 0);
  CHECK(imin.connection->neighbor_face == Face::kIMax);
  CheckConnectionsGeometric(o);
  CHECK_NOTHROW(ValidateGrid(o));
}

TEST_CASE("Connectivity file round trip reproduces the patches", "[hmb][grid]") {
  BoxConfig c;
  c.num_cells = {6, 6, 6};
  c.periodic = {false, true, false};
  const MultiBlockGrid g = MakeMultiBlockBox(c, {3, 1, 2}, 0.1, true);
  const std::string path = "hmb_connectivity_roundtrip.conn";
  WriteConnectivityFile(path, g);
  MultiBlockGrid h = g;
  for (int b = 0; b < h.num_blocks(); ++b) h.mutable_block(b).mutable_patches().clear();
  ReadConnectivityFile(path, h);
  for (int b = 0; b < g.num_blocks(); ++b) {
    const auto& pa = g.block(b).patches();
    const auto& pb = h.block(b).patches();
    REQUIRE(pa.size() == pb.size());
    for (std::size_t p = 0; p < pa.size(); ++p) {
      CHECK(pa[p].face == pb[p].face);
      CHECK(pa[p].nodes == pb[p].nodes);
      CHECK(pa[p].bc == pb[p].bc);
      CHECK(pa[p].connection == pb[p].connection);
    }
  }
  CHECK_NOTHROW(ValidateGrid(h));
  std::remove(path.c_str());
}

TEST_CASE("Connectivity file errors name file and line", "[hmb][grid]") {
  MultiBlockGrid g = MakeBox(BoxConfig{});
  const std::string path = "hmb_connectivity_bad.conn";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs("hmb_connectivity 1\nblocks 1\nblock 0 8 8 9\n", f);
    std::fclose(f);
  }
  CHECK_THROWS_WITH(ReadConnectivityFile(path, g),
                    Catch::Contains(path) && Catch::Contains("line 3") &&
                        Catch::Contains("(8,8,9) cells in the file"));
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs("hmb_connectivity 1\nbc 0 IMin 0 0 0 0 8 8 wal\n", f);
    std::fclose(f);
  }
  CHECK_THROWS_WITH(ReadConnectivityFile(path, g),
                    Catch::Contains("line 2") && Catch::Contains("unknown boundary condition 'wal'"));
  std::remove(path.c_str());
}

TEST_CASE("ValidateGrid errors: negative volume, unmatched face, size mismatch", "[hmb][grid]") {
  SECTION("negative volume names block and cell") {
    MultiBlockGrid g = MakeBox(BoxConfig{});
    g.mutable_block(0).node(3, 4, 5) -= Eigen::Vector3d(2.0, 0.0, 0.0);  // folds cell (2,3,4)
    CHECK_THROWS_WITH(ValidateGrid(g), Catch::Contains("block 0") &&
                                           Catch::Contains("non-positive volume") &&
                                           Catch::Contains("cell (2,3,4)"));
  }
  SECTION("unmatched face without a boundary condition") {
    BoxConfig c;
    c.bc = {};  // unassigned
    MultiBlockGrid g = MakeMultiBlockBox(c, {2, 1, 1});
    CHECK_THROWS_WITH(ValidateGrid(g), Catch::Contains("block 0") && Catch::Contains("face IMin") &&
                                           Catch::Contains("unmatched face without a boundary condition"));
  }
  SECTION("mismatched face sizes") {
    MultiBlockGrid g = MakeMultiBlockBox(BoxConfig{}, {2, 1, 1});
    // Shrink block 1's connection patch so the two sides disagree.
    auto& p = g.mutable_block(1).mutable_patches();
    for (auto& q : p)
      if (q.is_connected()) q.connection->transform.offset[1] += 1;
    CHECK_THROWS_WITH(ValidateGrid(g), Catch::Contains("block 1") && Catch::Contains("mismatched face sizes"));
  }
  SECTION("neighbour thinner than the ghost width") {
    BoxConfig c;
    c.num_cells = {3, 4, 4};
    MultiBlockGrid g = MakeMultiBlockBox(c, {3, 1, 1});
    CHECK_THROWS_WITH(ValidateGrid(g), Catch::Contains("cells thick normal to the face"));
  }
}
