// The hmb case file: a typed Case and ReadCase, which parses and validates it
// (common::ConfigDocument). The format is documented at the top of hmb_main.cc.
//
// Every error is an common::InputError whose message names the file, the line, the section, the
// key, the value and what was expected (unknown keys: "did you mean"); grid problems
// (negative volumes, unmatched faces, missing boundary conditions) name the case file and the
// grid key as well as the block, face and cell.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "common/hmb_nondim.h"
#include "hmb/grid/multiblock_grid.h"
#include "hmb/solver/flow_solver.h"

namespace hmb::app {

enum class TimeMode { kSteady, kDual, kExplicit };

/// A probe point, fixed in the grid (it moves with a moving grid), non-dimensional position.
struct ProbeCase {
  std::string name;
  Eigen::Vector3d position_nd{Eigen::Vector3d::Zero()};
};

/// Loads integrated over the no-slip wall faces of one family.
struct LoadsCase {
  std::string family;
  /// Moment reference point at t = 0 (moves with the grid) [-].
  Eigen::Vector3d moment_centre_nd{Eigen::Vector3d::Zero()};
  double reference_area_nd{1.0};    ///< A_ref / L_ref^2 of the coefficients [-].
  double reference_length_nd{1.0};  ///< l_ref / L_ref of the moment coefficients [-].
};

/// Rigid grid motion in the earth-fixed frame G (seed Section 2.4): node x0 (at t = 0) moves to
///   x(t) = c0 + v t + Rot(w t) (x0 - c0),
/// Rot(w t) the rotation by |w| t about w / |w|; the grid velocity is v + w x (x - c0 - v t).
struct MotionCase {
  bool enabled{false};
  Eigen::Vector3d velocity_nd{Eigen::Vector3d::Zero()};       ///< v / V_ref [-].
  Eigen::Vector3d rotation_rate_nd{Eigen::Vector3d::Zero()};  ///< w L_ref / V_ref [-].
  Eigen::Vector3d centre_nd{Eigen::Vector3d::Zero()};         ///< c0 / L_ref [-].

  Eigen::Vector3d Position(double t_nd, const Eigen::Vector3d& x0_nd) const;
  Eigen::Vector3d Velocity(double t_nd, const Eigen::Vector3d& x_nd) const;
};

/// One component of the coupling handshake: its loads are those on the no-slip walls of a family.
struct CouplingComponentCase {
  std::string name;         ///< Component name of the handshake, e.g. "fuselage".
  std::string wall_family;  ///< No-slip wall family of the grid.
};

/// [coupling]: the program serves the coupling.v1 protocol (coupling_proto/README.md) instead
/// of stepping on its own; the client's aircraft state moves the grid (apps/hmb/coupling_server.h).
struct CouplingCase {
  bool enabled{false};
  std::string endpoint{"tcp://127.0.0.1:*"};  ///< Bind address of rank 0.
  std::string aircraft_hash;                  ///< Must equal the client's.
  Eigen::Vector3d grid_origin_e_m{Eigen::Vector3d::Zero()};  ///< Origin of the z-up G in E [m].
  double hello_timeout_s{60.0};
  std::vector<CouplingComponentCase> components;
};

struct RestartCase {
  int write_every{0};        ///< Write every N steps (and at the end); 0: only at the end.
  bool write{false};         ///< [restart] write_every or file given.
  std::string file;          ///< In the output directory; "{step}" -> the step number.
  std::optional<std::string> read;  ///< Continue from this file.
};

struct Case {
  std::string path;  ///< The case file.
  grid::MultiBlockGrid grid;
  std::string grid_description;
  solver::SolverConfig config;
  double mach{0.0};
  double reynolds{0.0};
  /// Initial velocity (default: the free stream); e.g. a slightly inclined start to trigger
  /// vortex shedding early.
  Eigen::Vector3d initial_velocity_nd{Eigen::Vector3d::Zero()};
  TimeMode mode{TimeMode::kSteady};
  std::string mode_name;
  int steps{100};  ///< Last step number (a continued run goes on up to it).
  double dt_nd{0.0};
  int inner_iterations{20};
  double inner_tol{1e-3};
  double residual_drop{1e-8};
  double explicit_cfl{0.8};
  std::string out_dir{"."};
  std::string basename{"hmb"};
  int vtk_every{0};
  std::vector<ProbeCase> probes;
  std::vector<LoadsCase> loads;
  MotionCase motion;
  /// Given by [reference]: SI values of the non-dimensional ones (seed Table 2 columns).
  std::optional<common::HmbReference> reference;
  std::string reference_kind;  ///< "earth_fixed", "wind_tunnel" or "generic".
  RestartCase restart;
  CouplingCase coupling;
};

/// Reads and validates a case file. Throws common::InputError (see the file comment).
Case ReadCase(const std::string& path);

}  // namespace hmb::app
