#include "hfm/sim/simulation.h"

#include <cmath>
#include <stdexcept>

#include "common/units.h"
#include "hfm/dynamics/rigid_body.h"

namespace hfm::sim {

SimulationResult Simulate(const vehicle::Helicopter& helicopter, const vehicle::Environment& env,
                          const Eigen::VectorXd& x0, const ControlLaw& control,
                          const SimulationConfig& config, const Observer& observer,
                          loads::LoadsSource* loads, const ProgressCallback& progress) {
  if (!(config.duration >= 0.0))
    throw std::invalid_argument("Simulate: duration must be >= 0 s");
  const double dt = CalcTimeStep(helicopter, config.azimuth_step);
  const auto num_steps = static_cast<std::int64_t>(std::llround(config.duration / dt));
  const int steps_per_rev = config.azimuth_step.steps_per_revolution();
  StateIntegrator integrator(helicopter, env, config.method);
  IntegratorMemory memory;
  Eigen::VectorXd x = x0;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(vehicle::kNumControls);
  vehicle::Evaluation ev;
  loads::AircraftLoads external;
  Eigen::VectorXd x_start;
  for (std::int64_t n = 0; n < num_steps; ++n) {
    const double t = n * dt;
    control(t, x, &u);
    const loads::AircraftLoads* override_loads = nullptr;
    if (loads) {
      external = loads->CalcLoads({n, t, dt, &x, &u});
      override_loads = &external;
    }
    if (observer) x_start = x;
    integrator.Step(dt, u, &x, &memory, &ev, override_loads);
    if (observer) observer(n, t, x_start, u, ev);
    if (progress && steps_per_rev > 0 && n % steps_per_rev == 0)
      progress(static_cast<double>(n) / static_cast<double>(std::max<std::int64_t>(num_steps, 1)));
  }
  SimulationResult r;
  r.final_state = x;
  r.num_steps = num_steps;
  r.final_time = num_steps * dt;
  r.dt = dt;
  return r;
}

double CollectivePullup::CalcDeltaCollective(double t) const {
  if (t <= start || t >= start + duration) return 0.0;
  return amplitude * 0.5 * (1.0 - std::cos(2.0 * common::kPi * (t - start) / duration));
}

const std::vector<std::string>& OutputChannelNames() {
  static const std::vector<std::string> names = {
      "time_s",          "x_e_m",          "y_e_m",          "z_e_m",
      "u_m_per_s",       "v_m_per_s",      "w_m_per_s",      "p_deg_per_s",
      "q_deg_per_s",     "r_deg_per_s",    "phi_deg",        "theta_deg",
      "psi_deg",         "theta_0_deg",    "theta_1c_deg",   "theta_1s_deg",
      "theta_0T_deg",    "main_Fx_B_n",    "main_Fy_B_n",    "main_Fz_B_n",
      "main_thrust_n",   "main_power_w",   "tail_thrust_n",  "tail_power_w",
      "main_beta_1_deg", "main_lambda_0",  "total_Fx_B_n",   "total_Fy_B_n",
      "total_Fz_B_n",    "total_L_B_n_m",  "total_M_B_n_m",  "total_N_B_n_m"};
  return names;
}

void CalcOutputChannels(const vehicle::Helicopter& h, double t, const Eigen::VectorXd& x,
                        const Eigen::VectorXd& u, const vehicle::Evaluation& ev,
                        std::vector<double>* out) {
  using namespace dynamics;
  out->clear();
  out->push_back(t);
  out->push_back(x[kXe]);
  out->push_back(x[kYe]);
  out->push_back(x[kZe]);
  out->push_back(x[kU]);
  out->push_back(x[kV]);
  out->push_back(x[kW]);
  for (int i : {kP, kQ, kR, kPhi, kTheta, kPsi}) out->push_back(common::RadToDeg(x[i]));
  for (int i = 0; i < vehicle::kNumControls; ++i) out->push_back(common::RadToDeg(u[i]));
  for (int i = 0; i < 3; ++i) out->push_back(ev.main_rotor.F_aero_B[i]);
  out->push_back(ev.main_rotor.thrust);
  out->push_back(ev.main_rotor.power);
  out->push_back(ev.tail_rotor.thrust);
  out->push_back(ev.tail_rotor.power);
  out->push_back(common::RadToDeg(x[h.main_rotor_offset() + h.main_rotor().beta_index(0)]));
  out->push_back(x[h.main_rotor_offset() + h.main_rotor().inflow_index()]);
  for (int i = 0; i < 6; ++i) out->push_back(ev.residual[i]);
}

}  // namespace hfm::sim
