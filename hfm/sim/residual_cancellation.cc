#include "hfm/sim/residual_cancellation.h"

#include <cmath>
#include <stdexcept>

#include "common/units.h"
#include "hfm/dynamics/rigid_body.h"

namespace hfm::sim {

HeldStart HoldAndMeasureResidual(const vehicle::Helicopter& helicopter,
                                 const vehicle::Environment& env, const Eigen::VectorXd& x0,
                                 const Eigen::VectorXd& u, const SimulationConfig& config,
                                 int revolutions, loads::LoadsSource& loads,
                                 std::int64_t first_step) {
  if (revolutions < 1)
    throw std::invalid_argument("HoldAndMeasureResidual: revolutions must be >= 1, got " +
                                std::to_string(revolutions));
  const int steps_per_rev = config.azimuth_step.steps_per_revolution();
  Stepper stepper(helicopter, env, config);
  SimulationState state = stepper.Start(x0, first_step);
  vehicle::Evaluation ev;
  HeldStart out;
  const Eigen::Vector3d p0 = x0.segment<3>(dynamics::kXe);
  const int total = revolutions * steps_per_rev;
  for (int n = 0; n < total; ++n) {
    stepper.Advance(&state, u, &loads, &ev, vehicle::BodyMotion::kHeld);
    state.x.segment<3>(dynamics::kXe) = p0;  // frozen in space
    if (n >= total - steps_per_rev) out.residual += ev.residual;
  }
  out.state = state.x;
  out.residual /= steps_per_rev;
  out.num_steps = total;
  return out;
}

loads::AircraftLoads ResidualCancellingLoadsSource::CalcLoads(const loads::LoadsRequest& request) {
  loads::AircraftLoads l = inner_.CalcLoads(request);
  l.components.push_back({"residual_cancellation", cancel_.head<3>(), cancel_.tail<3>()});
  return l;
}

std::vector<std::string> ResidualCancellingLoadsSource::component_names() const {
  std::vector<std::string> names = inner_.component_names();
  names.push_back("residual_cancellation");
  return names;
}

}  // namespace hfm::sim
