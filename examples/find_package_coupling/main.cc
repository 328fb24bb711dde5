// Encodes a coupling.v1 StepRequest with the installed coupling library, sends it through the
// wire format (serialise, parse, validate) and decodes it again; then converts a load to the
// HMB non-dimensional grid-frame wire form and back. Both round trips must give back the
// values sent (to round-off): prints the largest differences and checks them.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>

#include <Eigen/Core>

#include "common/hmb_nondim.h"
#include "coupling/codec.h"
#include "coupling/types.h"
#include "coupling/v1/envelope.pb.h"

namespace {

double MaxDiff(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

int Run() {
  coupling::SessionAgreement agreement;
  agreement.dt = 0.01;
  agreement.nondim = common::MakeHmbEarthFixedReference(9.45, 21.0, 1.225);
  agreement.grid_frame = common::MakeHmbGridFrameZUp({20.0, -5.0, 3.0});
  agreement.components = {"main_rotor"};
  agreement.aircraft_hash = "find-package-example";

  coupling::StepInput in;
  in.step_index = 7;
  in.time = 0.07;
  in.dt = agreement.dt;
  in.body.p_EB_E = {102.1, -20.0, -50.0};
  in.body.euler_EB = {0.05, -0.023, 1.2};
  in.body.v_EB_B = {30.0, 0.5, -1.0};
  in.body.w_EB_B = {0.01, -0.02, 0.035};
  coupling::RotorState rotor;
  rotor.name = "main_rotor";
  rotor.azimuth = 0.7;
  rotor.shaft_speed = 21.0;
  rotor.blade_pitch.assign(5, 0.15);
  rotor.blade_flap.assign(5, 0.03);
  rotor.blade_flap_rate.assign(5, 0.0);
  in.rotors.push_back(rotor);

  coupling::v1::Envelope sent;
  sent.set_protocol_version(coupling::kProtocolVersion);
  *sent.mutable_step_request() = coupling::MakeStepRequest(in, agreement);
  const std::string bytes = coupling::SerializeEnvelope(sent, 1 << 20);
  const coupling::v1::Envelope received = coupling::ParseEnvelope(bytes, "example");
  const coupling::StepInput out = coupling::ReadStepRequest(received.step_request(), agreement);
  const double state_diff =
      std::max({MaxDiff(out.body.p_EB_E, in.body.p_EB_E), MaxDiff(out.body.euler_EB, in.body.euler_EB),
                MaxDiff(out.body.v_EB_B, in.body.v_EB_B), MaxDiff(out.body.w_EB_B, in.body.w_EB_B)});
  const bool same_step = out.step_index == in.step_index && out.rotors.size() == 1 &&
                         out.rotors[0].name == "main_rotor" &&
                         out.rotors[0].blade_pitch == rotor.blade_pitch;

  const Eigen::Vector3d F_Bcm_B(1200.0, -300.0, -9.0e4);
  const Eigen::Vector3d M_Bcm_B(-700.0, 2.0e3, 150.0);
  const coupling::WireLoad wire =
      coupling::MakeGridNondimLoad("main_rotor", F_Bcm_B, M_Bcm_B, in.body, agreement);
  const coupling::ComponentLoad back = coupling::ToBodyLoad(wire, in.body, agreement);
  const double load_diff = std::max(MaxDiff(back.F_Bcm_B, F_Bcm_B), MaxDiff(back.M_Bcm_B, M_Bcm_B));

  std::printf("coupling: StepRequest of %zu bytes (%s), state round trip %.1e, load round trip "
              "%.1e (wire force z %.6f non-dimensional)\n",
              bytes.size(), coupling::BodyName(received).c_str(), state_diff, load_diff,
              wire.force.z());
  const bool ok = same_step && state_diff < 1e-12 && load_diff < 1e-12 &&
                  wire.units == coupling::WireUnits::kHmbNondim;
  if (!ok) std::fprintf(stderr, "coupling_example: the round trip changed the values\n");
  return ok ? 0 : 1;
}

}  // namespace

int main() {
  try {
    return Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coupling_example: error: %s\n", e.what());
    return 1;
  }
}
