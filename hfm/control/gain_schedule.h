// Gain schedule over forward speed (seed Section 3.2: "at each time instant, we consider the
// closest trimmed condition of the helicopter and compute the associated linearised model";
// Section 5.1: the matrices are calculated before the manoeuvre): a table of trim points
// (x*, u*) and LQR gains K, one per forward speed; at each instant the point with the nearest
// forward speed is used (no interpolation, as in the seed). Ties go to the lower speed.
//
// File format (TOML, read by common/config_file.h):
//
//   [gain_schedule]
//   format = "hfm-gain-schedule"
//   version = 1
//   states = ["u", "v", "w", "p", "q", "r", "x_e", "y_e", "z_e", "phi", "theta", "psi"]
//   state_units = ["m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s", "m", "m", "m", "rad", ...]
//   controls = ["theta_0", "theta_1c", "theta_1s", "theta_0T"]
//   control_units = ["rad", "rad", "rad", "rad"]
//
//   [point.hover]                      # one table per trim point, in speed order; the label
//                                      #   is letters, digits and '_'
//   forward_speed_m_per_s = 0          # strictly increasing from point to point
//   trim_state = [...]                 # n numbers, units of state_units
//   trim_controls = [...]              # m numbers, units of control_units
//   K = [[...], ...]                   # m rows of n numbers, du = -K dx [control unit/state unit]
//
// Errors (common::InputError) name the file, line, section and key: missing or unknown keys,
// non-finite numbers, wrong sizes (expected vs got), speeds not increasing.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "hfm/control/care.h"
#include "hfm/core/vector_layout.h"
#include "hfm/linear/linear_model.h"

namespace hfm::control {

struct GainSchedulePoint {
  std::string label;
  double forward_speed{};          ///< [m/s]
  Eigen::VectorXd trim_state;      ///< x*, n.
  Eigen::VectorXd trim_controls;   ///< u*, m.
  Eigen::MatrixXd K;               ///< m x n, du_LQR = -K (x - x_ref).
};

class GainSchedule final {
 public:
  /// Throws std::invalid_argument (no points, sizes, non-finite, speeds not increasing).
  GainSchedule(VectorLayout states, VectorLayout controls, std::vector<GainSchedulePoint> points);

  /// Index of the point whose forward speed is nearest (ties: the lower speed).
  int FindNearestIndex(double forward_speed) const;
  const GainSchedulePoint& FindNearest(double forward_speed) const {
    return points_[static_cast<size_t>(FindNearestIndex(forward_speed))];
  }
  const std::vector<GainSchedulePoint>& points() const { return points_; }
  const VectorLayout& states() const { return states_; }
  const VectorLayout& controls() const { return controls_; }

 private:
  VectorLayout states_, controls_;
  std::vector<GainSchedulePoint> points_;
};

/// LQR gains (CalcLqr) for each linear model, keyed by its flight condition "forward_speed"
/// [m/s]; all models must have the same state and control names. Q is n x n, R m x m.
/// Throws std::invalid_argument (missing forward_speed, different layouts) and whatever
/// CalcLqr throws; a gain whose CARE solution is inaccurate is an error too (the diagnostics
/// are in the message), since a schedule must not silently carry a bad gain.
GainSchedule CalcGainSchedule(const std::vector<linear::LinearModel>& models,
                              const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                              const CareOptions& options = {});

GainSchedule ReadGainScheduleFile(const std::string& path);
GainSchedule ParseGainScheduleConfig(const std::string& text, const std::string& source_name);
std::string FormatGainScheduleConfig(const GainSchedule& schedule);
void WriteGainScheduleFile(const GainSchedule& schedule, const std::string& path);

}  // namespace hfm::control
