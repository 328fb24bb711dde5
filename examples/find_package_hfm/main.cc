// Loads an aircraft file with the installed libhfm, evaluates the model once (hover-like
// state, nominal controls) and prints the main-rotor thrust.
#include <cstdio>
#include <exception>

#include <Eigen/Core>

#include "common/units.h"
#include "hfm/vehicle/helicopter.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s AIRCRAFT_FILE\n", argv[0]);
    return 2;
  }
  try {
    const hfm::vehicle::Helicopter h = hfm::vehicle::Helicopter::FromFile(argv[1]);
    const hfm::vehicle::Environment env;
    const Eigen::VectorXd x = h.MakeInitialState(Eigen::Vector3d::Zero(), 0.0, 0.0, 0.0, env);
    Eigen::VectorXd u(hfm::vehicle::kNumControls);
    u << common::DegToRad(14.0), 0.0, 0.0, common::DegToRad(10.0);
    Eigen::VectorXd xDt;
    hfm::vehicle::Evaluation ev;
    h.CalcStateDerivatives(env, x, u, &xDt, &ev);
    std::printf("%s: main-rotor thrust %.1f N (weight %.1f N), %d states\n",
                h.config().name.c_str(), ev.main_rotor.thrust, h.weight(env), h.num_states());
    return ev.main_rotor.thrust > 0.0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hfm_example: error: %s\n", e.what());
    return 1;
  }
}
