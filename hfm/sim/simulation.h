// Simulation runs: fly the helicopter under a control law, sampling every step, optionally
// with the aerodynamic loads taken from an external loads source once per step (CFD coupling).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hfm/loads/loads_source.h"
#include "hfm/sim/integrator.h"
#include "hfm/vehicle/helicopter.h"

namespace hfm::sim {

struct SimulationConfig {
  AzimuthStep azimuth_step{AzimuthStep::FromDegrees(1.0)};  ///< Main-rotor azimuth step (1 deg).
  IntegrationMethod method{IntegrationMethod::kRk4};
  double duration{};  ///< [s]
};

/// Controls at time t [s] for state x; writes u (kNumControls entries) [rad].
using ControlLaw = std::function<void(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u)>;
/// Called at the start of every step (and once at the end) with the evaluation at (t, x, u).
using Observer = std::function<void(std::int64_t step, double t, const Eigen::VectorXd& x,
                                    const Eigen::VectorXd& u, const vehicle::Evaluation& ev)>;
/// Progress in [0, 1], called about once per simulated revolution.
using ProgressCallback = std::function<void(double fraction)>;

struct SimulationResult {
  Eigen::VectorXd final_state;
  std::int64_t num_steps{};
  double final_time{};
  double dt{};
};

/// Flies from x0 at t = 0 for config.duration. If loads is given, the aerodynamic loads on the
/// rigid body come from it (requested at the start of each step, held over the step).
SimulationResult Simulate(const vehicle::Helicopter& helicopter, const vehicle::Environment& env,
                          const Eigen::VectorXd& x0, const ControlLaw& control,
                          const SimulationConfig& config, const Observer& observer = {},
                          loads::LoadsSource* loads = nullptr,
                          const ProgressCallback& progress = {});

/// The seed's single-input collective pull-up (Section 5.3, Fig. 14): the collective rises by
/// `amplitude` and returns over `duration` as a raised cosine,
///   delta_theta_0(t) = amplitude (1 - cos(2 pi (t - start) / duration)) / 2,
/// zero outside [start, start + duration]. The seed says "a simple 2 s sinusoidal pull-up that
/// increases the value of the collective by 5 deg and then returns it to the original value";
/// the raised cosine is that sinusoid with continuous slope at both ends (our choice).
struct CollectivePullup {
  double start{0.5};                       ///< [s]
  double duration{2.0};                    ///< [s]
  double amplitude{0.08726646259971647};   ///< [rad] (5 deg)
  double CalcDeltaCollective(double t) const;
};

/// Output channels for time histories (CSV columns and plots): names carry their units.
/// Angles are written in degrees (I/O convention), everything else in SI.
const std::vector<std::string>& OutputChannelNames();
/// Fills out (OutputChannelNames().size() values) for one instant.
void CalcOutputChannels(const vehicle::Helicopter& helicopter, double t, const Eigen::VectorXd& x,
                        const Eigen::VectorXd& u, const vehicle::Evaluation& ev,
                        std::vector<double>* out);

}  // namespace hfm::sim
