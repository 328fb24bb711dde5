// Connectivity search (coincident faces, 8 orientations) and grid validation.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/error.h"
#include "hmb/grid/metrics.h"
#include "hmb/grid/multiblock_grid.h"

namespace hmb::grid {

namespace {

// Tangential directions of a face's normal direction d, increasing.
std::array<int, 2> Tangential(int d) {
  if (d == 0) return {1, 2};
  if (d == 1) return {0, 2};
  return {0, 1};
}

std::string BlockLabel(const Block& b) {
  std::string s = "block " + std::to_string(b.id());
  if (!b.name().empty()) s += " ('" + b.name() + "')";
  return s;
}

// Smallest edge length touching the nodes of a face patch (tangential edges on the face and
// the normal edges to the next node layer inside).
double MinEdgeNearPatch(const Block& b, Face f, const IndexBox& nodes) {
  const int d = FaceDirection(f);
  const int inward = FaceIsMax(f) ? -1 : 1;
  double h = std::numeric_limits<double>::infinity();
  for (int k = nodes.lo(2); k <= nodes.hi(2); ++k)
    for (int j = nodes.lo(1); j <= nodes.hi(1); ++j)
      for (int i = nodes.lo(0); i <= nodes.hi(0); ++i) {
        const IntVect n{i, j, k};
        const Eigen::Vector3d& x = b.node(n);
        for (int t = 0; t < 3; ++t) {
          IntVect m = n;
          if (t == d) {
            m[t] += inward;
            if (m[t] < 0 || m[t] > b.num_cells(t)) continue;
          } else {
            m[t] += 1;
            if (m[t] > nodes.hi(t)) continue;
          }
          const double e = (b.node(m) - x).norm();
          if (e > 0.0) h = std::min(h, e);
        }
      }
  return h;
}

double FaceAreaMagnitudeSum(const Block& b, Face f) {
  const int d = FaceDirection(f);
  const auto t = Tangential(d);
  const int fixed = FaceIsMax(f) ? b.num_cells(d) : 0;
  double a = 0.0;
  IntVect n{};
  n[d] = fixed;
  for (int v = 0; v < b.num_cells(t[1]); ++v)
    for (int u = 0; u < b.num_cells(t[0]); ++u) {
      n[t[0]] = u;
      n[t[1]] = v;
      a += FaceAreaVector(b, d, n[0], n[1], n[2]).norm();
    }
  return a;
}

// Builds the node transform from face fa of A to face fb of B for an orientation.
IndexTransform MakeTransform(const Block& A, Face fa, const Block& B, Face fb, bool swap,
                             bool flip_u, bool flip_v) {
  const int da = FaceDirection(fa), db = FaceDirection(fb);
  const auto ta = Tangential(da), tb = Tangential(db);
  IndexTransform T;
  T.perm[da] = db;
  T.sign[da] = FaceIsMax(fa) != FaceIsMax(fb) ? 1 : -1;
  const int a_face = FaceIsMax(fa) ? A.num_cells(da) : 0;
  const int b_face = FaceIsMax(fb) ? B.num_cells(db) : 0;
  T.offset[db] = b_face - T.sign[da] * a_face;
  // A's first tangential axis -> B's axis tb[swap ? 1 : 0] with flip (swap ? flip_v : flip_u).
  const int b_of_u = swap ? tb[1] : tb[0];
  const int b_of_v = swap ? tb[0] : tb[1];
  const bool flip_of_u = swap ? flip_v : flip_u;
  const bool flip_of_v = swap ? flip_u : flip_v;
  T.perm[ta[0]] = b_of_u;
  T.perm[ta[1]] = b_of_v;
  T.sign[ta[0]] = flip_of_u ? -1 : 1;
  T.sign[ta[1]] = flip_of_v ? -1 : 1;
  T.offset[b_of_u] = flip_of_u ? B.num_cells(b_of_u) : 0;
  T.offset[b_of_v] = flip_of_v ? B.num_cells(b_of_v) : 0;
  return T;
}

// Max distance |x_B(T n) - (x_A(n) + t)| over the nodes of box (A's node indices); early exit
// above tol. Returns +inf if a mapped node falls outside B.
double MaxMismatch(const Block& A, const IndexBox& box, const Block& B, const IndexTransform& T,
                   const Eigen::Vector3d& t, double tol, bool corners_only) {
  const IndexBox bn = B.node_box();
  double worst = 0.0;
  auto check = [&](const IntVect& n) {
    const IntVect m = T.MapNode(n);
    if (!bn.contains(m)) return false;
    const double e = (B.node(m) - (A.node(n) + t)).norm();
    worst = std::max(worst, e);
    return e <= tol;
  };
  if (corners_only) {
    for (int c = 0; c < 8; ++c) {
      const IntVect n{(c & 1) ? box.hi(0) : box.lo(0), (c & 2) ? box.hi(1) : box.lo(1),
                      (c & 4) ? box.hi(2) : box.lo(2)};
      if (!check(n)) return std::numeric_limits<double>::infinity();
    }
    return worst;
  }
  for (int k = box.lo(2); k <= box.hi(2); ++k)
    for (int j = box.lo(1); j <= box.hi(1); ++j)
      for (int i = box.lo(0); i <= box.hi(0); ++i)
        if (!check({i, j, k})) return std::numeric_limits<double>::infinity();
  return worst;
}

bool IsSingleFreePatch(const Block& b, Face f) {
  const auto p = b.PatchesOfFace(f);
  return p.size() == 1 && !b.patches()[static_cast<std::size_t>(p[0])].is_connected() &&
         b.patches()[static_cast<std::size_t>(p[0])].nodes == b.FaceNodeBox(f);
}

}  // namespace

int FindConnectivity(MultiBlockGrid& grid, const ConnectivityOptions& options) {
  struct FaceRef {
    int block;
    Face face;
    double h;
    Eigen::Vector3d bb_lo, bb_hi;
  };
  std::vector<FaceRef> faces;
  for (const Block& b : grid.blocks())
    for (int f = 0; f < kNumFaces; ++f) {
      const Face face = static_cast<Face>(f);
      if (!IsSingleFreePatch(b, face)) continue;
      if (FaceAreaMagnitudeSum(b, face) <= 0.0) continue;  // degenerate (axis, pole)
      const IndexBox nb = b.FaceNodeBox(face);
      FaceRef r{b.id(), face, MinEdgeNearPatch(b, face, nb),
                Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
                Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())};
      for (int k = nb.lo(2); k <= nb.hi(2); ++k)
        for (int j = nb.lo(1); j <= nb.hi(1); ++j)
          for (int i = nb.lo(0); i <= nb.hi(0); ++i) {
            r.bb_lo = r.bb_lo.cwiseMin(b.node(i, j, k));
            r.bb_hi = r.bb_hi.cwiseMax(b.node(i, j, k));
          }
      faces.push_back(r);
    }
  std::vector<Eigen::Vector3d> translations{Eigen::Vector3d::Zero()};
  for (const auto& t : options.periodic_translations) {
    translations.push_back(t);
    translations.push_back(-t);
  }
  std::vector<bool> used(faces.size(), false);
  int found = 0;
  for (std::size_t a = 0; a < faces.size(); ++a) {
    if (used[a]) continue;
    for (std::size_t c = a + 1; c < faces.size() && !used[a]; ++c) {
      if (used[c]) continue;
      const FaceRef& FA = faces[a];
      const FaceRef& FB = faces[c];
      if (FA.block == FB.block && !options.allow_self_connection) continue;
      const Block& A = grid.block(FA.block);
      const Block& B = grid.block(FB.block);
      const double tol = options.rel_tol * std::min(FA.h, FB.h);
      const auto ta = Tangential(FaceDirection(FA.face));
      const auto tb = Tangential(FaceDirection(FB.face));
      const int nua = A.num_cells(ta[0]), nva = A.num_cells(ta[1]);
      const int nub = B.num_cells(tb[0]), nvb = B.num_cells(tb[1]);
      for (const Eigen::Vector3d& t : translations) {
        if (used[a]) break;
        // Bounding boxes must coincide after translation.
        if (((FA.bb_lo + t) - FB.bb_lo).cwiseAbs().maxCoeff() > tol ||
            ((FA.bb_hi + t) - FB.bb_hi).cwiseAbs().maxCoeff() > tol)
          continue;
        for (int o = 0; o < 8 && !used[a]; ++o) {
          const bool swap = o & 4, flip_u = o & 1, flip_v = o & 2;
          if (!swap && (nua != nub || nva != nvb)) continue;
          if (swap && (nua != nvb || nva != nub)) continue;
          const IndexTransform T = MakeTransform(A, FA.face, B, FB.face, swap, flip_u, flip_v);
          const IndexBox box = A.FaceNodeBox(FA.face);
          if (MaxMismatch(A, box, B, T, t, tol, true) > tol) continue;
          if (MaxMismatch(A, box, B, T, t, tol, false) > tol) continue;
          Connection ca{FB.block, FB.face, T, t};
          Connection cb{FA.block, FA.face, T.Inverse(), -t};
          grid.mutable_block(FA.block).SetFaceConnection(FA.face, ca);
          grid.mutable_block(FB.block).SetFaceConnection(FB.face, cb);
          used[a] = used[c] = true;
          ++found;
        }
      }
    }
  }
  return found;
}

void ValidateGrid(const MultiBlockGrid& grid, const ValidationOptions& options) {
  for (const Block& b : grid.blocks()) {
    const IntVect n = b.num_cells();
    // 1. Cell volumes.
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          const double v = HexVolume(CellNodes(b, i, j, k));
          if (!(v > 0.0)) {
            std::ostringstream os;
            os << "hmb grid: " << BlockLabel(b) << " cell " << ToString({i, j, k})
               << ": non-positive volume " << v
               << " m^3 (inverted or degenerate cell; check that the block's i, j, k directions "
                  "are right-handed)";
            throw common::InputError(os.str());
          }
        }
    // 2. Patches cover each face exactly once.
    for (int f = 0; f < kNumFaces; ++f) {
      const Face face = static_cast<Face>(f);
      const int d = FaceDirection(face);
      const auto t = Tangential(d);
      const IndexBox fb = b.FaceNodeBox(face);
      std::vector<int> cover(static_cast<std::size_t>(n[t[0]] * n[t[1]]), 0);
      for (int p : b.PatchesOfFace(face)) {
        const FacePatch& P = b.patches()[static_cast<std::size_t>(p)];
        if (P.nodes.intersect(fb) != P.nodes || P.nodes.length(d) != 1 || P.nodes.empty()) {
          throw common::InputError("hmb grid: " + BlockLabel(b) + " face " + FaceName(face) +
                                ": patch " + P.nodes.ToString() + " is not on the face " +
                                fb.ToString());
        }
        for (int v = P.nodes.lo(t[1]); v < P.nodes.hi(t[1]); ++v)
          for (int u = P.nodes.lo(t[0]); u < P.nodes.hi(t[0]); ++u)
            ++cover[static_cast<std::size_t>(u + n[t[0]] * v)];
      }
      for (int v = 0; v < n[t[1]]; ++v)
        for (int u = 0; u < n[t[0]]; ++u) {
          const int c = cover[static_cast<std::size_t>(u + n[t[0]] * v)];
          if (c != 1) {
            IntVect cell{};
            cell[d] = FaceIsMax(face) ? n[d] - 1 : 0;
            cell[t[0]] = u;
            cell[t[1]] = v;
            throw common::InputError("hmb grid: " + BlockLabel(b) + " face " + FaceName(face) +
                                  ": face of cell " + ToString(cell) +
                                  (c == 0 ? " is not covered by any patch"
                                          : " is covered by " + std::to_string(c) + " patches"));
          }
        }
    }
    // 3./4./5./6. Boundary conditions and connections.
    for (const FacePatch& P : b.patches()) {
      const std::string where = "hmb grid: " + BlockLabel(b) + " face " + FaceName(P.face) +
                                " patch " + P.nodes.ToString();
      if (!P.is_connected()) {
        if (P.bc.type == BcType::kUnassigned)
          throw common::InputError(where +
                                ": unmatched face without a boundary condition (no coincident "
                                "face found; set a boundary condition or check the neighbour's "
                                "coordinates)");
        continue;
      }
      const Connection& C = *P.connection;
      if (C.neighbor_block < 0 || C.neighbor_block >= grid.num_blocks())
        throw common::InputError(where + ": connection to block " + std::to_string(C.neighbor_block) +
                              ", but the grid has blocks 0.." +
                              std::to_string(grid.num_blocks() - 1));
      const Block& B = grid.block(C.neighbor_block);
      const std::string to = " -> " + BlockLabel(B) + " face " + FaceName(C.neighbor_face);
      // Image of the patch.
      const IntVect m0 = C.transform.MapNode(P.nodes.lo());
      const IntVect m1 = C.transform.MapNode(P.nodes.hi());
      IndexBox img({std::min(m0[0], m1[0]), std::min(m0[1], m1[1]), std::min(m0[2], m1[2])},
                   {std::max(m0[0], m1[0]), std::max(m0[1], m1[1]), std::max(m0[2], m1[2])},
                   Centring::kNode);
      const IndexBox nbface = B.FaceNodeBox(C.neighbor_face);
      if (img.intersect(nbface) != img || C.transform.perm[FaceDirection(P.face)] !=
                                              FaceDirection(C.neighbor_face)) {
        throw common::InputError(where + to + ": mismatched face sizes: the patch (" +
                              std::to_string(P.nodes.lengths()[0]) + "x" +
                              std::to_string(P.nodes.lengths()[1]) + "x" +
                              std::to_string(P.nodes.lengths()[2]) + " nodes) maps to " +
                              img.ToString() + ", which is not on the neighbour's face " +
                              nbface.ToString());
      }
      // Symmetric partner.
      bool partner = false;
      for (const FacePatch& Q : B.patches())
        if (Q.face == C.neighbor_face && Q.nodes == img && Q.is_connected() &&
            Q.connection->neighbor_block == b.id() && Q.connection->neighbor_face == P.face &&
            Q.connection->transform == C.transform.Inverse())
          partner = true;
      if (!partner)
        throw common::InputError(where + to + ": the neighbour has no patch " + img.ToString() +
                              " connected back with the inverse transform (mismatched face "
                              "sizes or one-sided connection)");
      const double tol = options.rel_tol * std::min(MinEdgeNearPatch(b, P.face, P.nodes),
                                                    MinEdgeNearPatch(B, C.neighbor_face, img));
      const double e = MaxMismatch(b, P.nodes, B, C.transform, C.translation,
                                   std::numeric_limits<double>::infinity(), false);
      if (e > tol) {
        std::ostringstream os;
        os << where << to << ": connected nodes do not coincide (max distance " << e
           << " m, tolerance " << tol << " m)";
        throw common::InputError(os.str());
      }
      if (B.num_cells(FaceDirection(C.neighbor_face)) < options.ghost_width)
        throw common::InputError(where + to + ": the neighbour is " +
                              std::to_string(B.num_cells(FaceDirection(C.neighbor_face))) +
                              " cells thick normal to the face, but the ghost width " +
                              std::to_string(options.ghost_width) + " needs at least that many");
    }
  }
}

}  // namespace hmb::grid
