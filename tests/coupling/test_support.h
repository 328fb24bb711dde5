// Shared by the coupling tests and their peer process: the agreement both sides use, the
// analytic loads the test peer returns, and a child-process helper.
#pragma once

#include <string>
#include <vector>

#include "coupling/types.h"
#include "hfm/core/frames.h"

namespace coupling::testing {

/// A Sea King-like agreement: earth-fixed HMB reference, z-up grid frame off the origin.
inline SessionAgreement MakeTestAgreement(const std::string& hash = "sk-test-hash", double dt = 0.01) {
  SessionAgreement a;
  a.dt = dt;
  a.nondim = common::MakeHmbEarthFixedReference(9.45, 21.0, 1.225);
  a.grid_frame = common::MakeHmbGridFrameZUp({20.0, -5.0, 3.0});
  a.components = {"main_rotor", "tail_rotor", "fuselage"};
  a.aircraft_hash = hash;
  return a;
}

/// Loads the test peer returns for component k (SI, about the CG, in B): smooth functions of
/// the state so that a wrong conversion or a swapped component shows.
inline void CalcTestLoad(const StepInput& in, size_t k, Eigen::Vector3d* F_B, Eigen::Vector3d* M_B) {
  const double s = static_cast<double>(k + 1);
  *F_B = s * 100.0 * in.body.v_EB_B + Eigen::Vector3d(10.0 * s, -3.0, -5e4 / s) +
         Eigen::Vector3d::Constant(static_cast<double>(in.step_index));
  *M_B = s * 1000.0 * in.body.w_EB_B + Eigen::Vector3d(-7.0 * s, 2e3, 1e2 * s);
}

/// A plausible state for step i.
inline StepInput MakeTestInput(int64_t i, double dt = 0.01) {
  StepInput in;
  in.step_index = i;
  in.time = static_cast<double>(i) * dt;
  in.dt = dt;
  in.body.p_EB_E = {100.0 + 30.0 * in.time, -20.0, -50.0};
  in.body.euler_EB = {0.05, -0.03 + 0.001 * static_cast<double>(i), 1.2};
  in.body.v_EB_B = {30.0, 0.5, -1.0};
  in.body.w_EB_B = {0.01, -0.02, 0.005 * static_cast<double>(i)};
  RotorState r;
  r.name = "main_rotor";
  r.azimuth = 0.1 * static_cast<double>(i);
  r.shaft_speed = 21.0;
  r.blade_pitch.assign(5, 0.15);
  r.blade_flap.assign(5, 0.03);
  r.blade_flap_rate.assign(5, 0.0);
  in.rotors.push_back(r);
  return in;
}

}  // namespace coupling::testing
