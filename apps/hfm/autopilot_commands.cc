// hfm linearize, hfm lqr, and hfm fly --trajectory ... --autopilot lqr (seed Section 3.2, 5.2).
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "commands.h"
#include "hfm/control/ads33.h"
#include "hfm/control/autopilot.h"
#include "hfm/control/lqr.h"
#include "common/error.h"
#include "common/units.h"
#include "common/config_file.h"
#include "common/csv_writer.h"
#include "common/plot.h"
#include "hfm/linear/linearize.h"
#include "hfm/sim/simulation.h"
#include "progress.h"
#include "time_history.h"

namespace hfm::apps {
namespace {

struct AutopilotSettings {
  Eigen::VectorXd q_diagonal;
  Eigen::VectorXd r_diagonal;
  control::PiAugmentationConfig pi;
  double control_authority{};  // [rad]
};

// The defaults are those of examples/autopilot/sea_king_lqr_pi.toml.
AutopilotSettings DefaultSettings() {
  AutopilotSettings s;
  s.q_diagonal.resize(12);
  s.q_diagonal << 0.25, 0.25, 0.25, 25.0, 25.0, 25.0, 4.0, 4.0, 4.0, 100.0, 100.0, 400.0;
  s.r_diagonal = Eigen::VectorXd::Constant(4, 400.0);
  s.pi.K_P.setZero();
  s.pi.K_I << -0.002, 0.002, 0.002, -0.01;
  s.control_authority = common::DegToRad(10.0);
  return s;
}

AutopilotSettings ReadSettings(const std::string& path, int num_states, int num_controls) {
  const common::ConfigDocument doc = common::ConfigDocument::ParseFile(path);
  AutopilotSettings s = DefaultSettings();
  const common::ConfigSection& lqr = doc.Section("lqr");
  const auto to_vector = [](const std::vector<double>& v) {
    return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())).eval();
  };
  s.q_diagonal = to_vector(lqr.GetDoubleList("q_diagonal", static_cast<size_t>(num_states),
                                             common::Range::NonNegative()));
  s.r_diagonal = to_vector(lqr.GetDoubleList("r_diagonal", static_cast<size_t>(num_controls),
                                             common::Range::Positive()));
  if (doc.HasSection("pi")) {
    const common::ConfigSection& pi = doc.Section("pi");
    s.pi.K_P = to_vector(pi.GetDoubleList("k_p", 4));
    s.pi.K_I = to_vector(pi.GetDoubleList("k_i", 4));
    s.control_authority =
        common::DegToRad(pi.GetDouble("control_authority_deg", common::Range::OpenClosed(0.0, 45.0)));
  }
  doc.CheckAllConsumed();
  return s;
}

std::vector<double> ParseSpeedList(const std::string& text) {
  std::vector<double> speeds;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !(v >= 0.0 && v <= 90.0))
      throw common::InputError("--schedule-speeds-mps: '" + item +
                       "' is not a speed in [0, 90] m/s (expected a comma-separated list, "
                       "e.g. 5,10,15)");
    speeds.push_back(v);
  }
  if (speeds.empty()) throw common::InputError("--schedule-speeds-mps: expected at least one speed");
  return speeds;
}

void PrintLqr(const control::LqrResult& r, const linear::LinearModel& model) {
  std::printf("LQR gain K (%d x %d), du = -K dx; rows: controls, columns: states\n",
              static_cast<int>(r.K.rows()), static_cast<int>(r.K.cols()));
  std::printf("%12s", "");
  for (int j = 0; j < model.num_states(); ++j) std::printf(" %10s", model.states()[j].name.c_str());
  std::printf("\n");
  for (int i = 0; i < r.K.rows(); ++i) {
    std::printf("%12s", model.controls()[i].name.c_str());
    for (int j = 0; j < r.K.cols(); ++j) std::printf(" %10.3g", r.K(i, j));
    std::printf("\n");
  }
  std::printf("Riccati residual / |Q| = %.3g (%s)\nclosed-loop eigenvalues [1/s]:\n",
              r.relative_residual, r.diagnostics.c_str());
  for (const auto& ev : r.closed_loop_eigenvalues)
    std::printf("  %12.5f %+12.5fi\n", ev.real(), ev.imag());
}

}  // namespace

void DeclareLinearize(io::CommandSet& set) {
  io::Command& c = set.Add("linearize", "Linear model about a trim point (seed eq. (17)-(19))");
  AddAircraftOptions(c);
  c.AddDouble("speed-mps", "trim speed [m/s]", common::Range::Closed(0.0, 90.0), 10.0);
  c.AddPath("out", "linear-model file (JSON, format hfm-linear-model)").Required();
}

int RunLinearize(const io::ParsedArgs& args) {
  const vehicle::Helicopter h = vehicle::Helicopter::FromFile(args.GetString("aircraft"));
  const vehicle::Environment env = ReadEnvironment(args);
  const trim::TrimConfig tc = ReadTrimConfig(args);
  trim::TrimCondition cond;
  cond.speed = args.GetDouble("speed-mps");
  const trim::TrimResult r = TrimOrExit(h, env, cond, tc, false);
  linear::LinearizeConfig lc;
  lc.azimuth_step = tc.azimuth_step;
  lc.method = tc.method;
  const linear::LinearModel model = linear::CalcLinearModel(h, env, r, lc);
  linear::WriteLinearModelFile(model, args.GetString("out"));
  std::printf("wrote %s\n%s", args.GetString("out").c_str(),
              linear::FormatModes(model, linear::CalcModes(model)).c_str());
  return 0;
}

void DeclareLqr(io::CommandSet& set) {
  io::Command& c = set.Add("lqr", "LQR gain for any linear-model file (seed eq. (20)-(23))");
  c.AddPath("model", "linear-model file (JSON, format hfm-linear-model)").Required();
  c.AddPath("weights",
            "weights file with [lqr] q_diagonal and r_diagonal (see "
            "examples/autopilot/sea_king_lqr_pi.toml); default: the Sea King weights, for "
            "models with 12 states and 4 controls");
}

int RunLqr(const io::ParsedArgs& args) {
  const linear::LinearModel model = linear::ReadLinearModelFile(args.GetString("model"));
  AutopilotSettings s;
  if (auto w = args.GetOptionalString("weights")) {
    s = ReadSettings(*w, model.num_states(), model.num_controls());
  } else {
    s = DefaultSettings();
    if (model.num_states() != 12 || model.num_controls() != 4)
      throw common::InputError(args.GetString("model") + ": the model has " +
                       std::to_string(model.num_states()) + " states and " +
                       std::to_string(model.num_controls()) +
                       " controls; give --weights for it (the defaults are for 12 and 4)");
  }
  const Eigen::MatrixXd Q = s.q_diagonal.asDiagonal();
  const Eigen::MatrixXd R = s.r_diagonal.asDiagonal();
  const control::LqrResult r = control::CalcLqr(model.A(), model.B(), Q, R);
  PrintLqr(r, model);
  return 0;
}

int RunAutopilotFlight(const io::ParsedArgs& args) {
  const vehicle::Helicopter h = vehicle::Helicopter::FromFile(args.GetString("aircraft"));
  const vehicle::Environment env = ReadEnvironment(args);
  const trim::TrimConfig tc = ReadTrimConfig(args);
  const std::string prefix = args.GetString("out");

  // The trajectory: a built-in landing segment of the seed (Fig. 11) or a file.
  const std::string which = args.GetString("trajectory");
  control::LandingManoeuvreConfig landing;
  control::Trajectory traj = [&] {
    if (which == "lateral-reposition") {
      landing.station_B = Eigen::Vector3d(0, 0, -25);
      return control::MakeLateralRepositionTrajectory(landing);
    }
    if (which == "descent") {
      landing.station_B = Eigen::Vector3d(0, -18, -25);
      return control::MakeDescentTrajectory(landing);
    }
    if (which == "landing") return control::MakeLandingTrajectory(landing);
    return control::ReadTrajectoryFile(which);
  }();
  const bool builtin = which == "lateral-reposition" || which == "descent" || which == "landing";

  const AutopilotSettings s = args.GetOptionalString("autopilot-config")
                                  ? ReadSettings(*args.GetOptionalString("autopilot-config"), 12, 4)
                                  : DefaultSettings();
  // Gain schedule: trim and linearise at each speed (seed: "closest trimmed condition").
  std::vector<linear::LinearModel> models;
  std::vector<trim::TrimResult> trims;
  linear::LinearizeConfig lc;
  lc.azimuth_step = tc.azimuth_step;
  lc.method = tc.method;
  ProgressReporter schedule_progress("gain schedule");
  const auto schedule_start = std::chrono::steady_clock::now();
  const std::vector<double> speeds = ParseSpeedList(args.GetString("schedule-speeds-mps"));
  for (size_t i = 0; i < speeds.size(); ++i) {
    trim::TrimCondition cond;
    cond.speed = speeds[i];
    cond.heading = traj.Evaluate(traj.start_time()).psi;
    trims.push_back(TrimOrExit(h, env, cond, tc, false));
    models.push_back(linear::CalcLinearModel(h, env, trims.back(), lc));
    schedule_progress.Report(static_cast<double>(i + 1) / speeds.size());
  }
  schedule_progress.Done();
  const control::GainSchedule schedule = control::CalcGainSchedule(
      models, Eigen::MatrixXd(s.q_diagonal.asDiagonal()), Eigen::MatrixXd(s.r_diagonal.asDiagonal()));
  std::printf("gain schedule: %zu point(s) trimmed, linearised and LQR-designed in %.2f s\n",
              speeds.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - schedule_start).count());

  // Start trimmed at the trajectory's start, at the speed nearest to it.
  const control::TrajectorySample start = traj.Evaluate(traj.start_time());
  const int first = schedule.FindNearestIndex(start.v_E.head<2>().norm());
  const trim::TrimResult& trim0 = trims[static_cast<size_t>(first)];
  control::PiAugmentationConfig pi = s.pi;
  pi.u_min = trim0.controls - Eigen::Vector4d::Constant(s.control_authority);
  pi.u_max = trim0.controls + Eigen::Vector4d::Constant(s.control_authority);
  const double dt = sim::CalcTimeStep(h, tc.azimuth_step);
  const auto& mr = h.main_rotor().config();
  const control::Autopilot ap(schedule, pi, traj,
                              control::BladePassageFilter(12, mr.num_blades, mr.rotor_speed, dt));
  Eigen::VectorXd x = trim0.state;
  x.segment<3>(dynamics::kXe) = start.p_E;
  control::AutopilotState aps = ap.MakeState(x.head<12>());
  sim::StateIntegrator integrator(h, env, tc.method);
  sim::IntegratorMemory memory;
  vehicle::Evaluation ev;

  std::vector<std::string> columns = sim::OutputChannelNames();
  for (const char* c : {"target_x_e_m", "target_y_e_m", "target_z_e_m", "target_psi_deg"})
    columns.push_back(c);
  common::CsvWriter csv(prefix + ".csv", columns);
  control::ads33::FlownHistory flown;
  TimeHistory history;
  history.names = columns;
  std::vector<std::vector<double>>& rows = history.rows;
  std::vector<double> row;
  const double t0 = traj.start_time(), t1 = traj.end_time();
  const auto steps = static_cast<std::int64_t>(std::llround((t1 - t0) / dt));
  ProgressReporter progress("autopilot flight");
  const auto flight_start = std::chrono::steady_clock::now();
  for (std::int64_t k = 0; k <= steps; ++k) {
    const double t = t0 + k * dt;
    const control::AutopilotOutput out = ap.Update(t, x.head<12>(), &aps);
    const Eigen::VectorXd u = out.command.u;
    const Eigen::VectorXd x_start = x;
    integrator.Step(dt, u, &x, &memory, &ev);
    aps.integrator += dt * out.command.integratorDt;
    sim::CalcOutputChannels(h, t, x_start, u, ev, &row);
    const control::TrajectorySample ref = traj.Evaluate(t);
    row.insert(row.end(), {ref.p_E.x(), ref.p_E.y(), ref.p_E.z(), common::RadToDeg(ref.psi)});
    csv.WriteRow(row);
    rows.push_back(row);
    flown.time.push_back(t);
    flown.p_E.push_back(x_start.segment<3>(dynamics::kXe));
    flown.psi.push_back(x_start[dynamics::kPsi]);
    if (k % 360 == 0) progress.Report(static_cast<double>(k) / static_cast<double>(steps));
  }
  progress.Done();
  const double flight_wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - flight_start).count();
  std::printf("flight: %.2f s simulated in %.2f s wall (%.1fx real time, %s, %.2f deg steps)\n",
              t1 - t0, flight_wall, (t1 - t0) / flight_wall, sim::ToString(tc.method).c_str(),
              tc.azimuth_step.deg());
  std::printf("wrote %s (%zu samples)\n", (prefix + ".csv").c_str(), rows.size());

  // ADS-33E-PRF style checks (limits from hfm/control/ads33.cc; see there for what is built in).
  if (builtin && which != "landing") {
    const control::ads33::MteSpec spec = which == "descent"
                                             ? control::ads33::MakeDescentSpec()
                                             : control::ads33::MakeLateralRepositionSpec();
    const auto results = control::ads33::CheckMte(spec, traj, flown, landing.start_delay, t1);
    std::printf("%s:\n%s", spec.name.c_str(), control::ads33::FormatResults(results).c_str());
  }

  if (!args.GetFlag("no-plots")) {
    const auto col = [&](const std::string& name, double scale = 1.0) {
      return history.Column(name, scale);
    };
    const auto t = col("time_s");
    const std::string xl = "time [s]";
    // Seed Figs 12-13 layout: (a) positions with the target, (b) attitude, (c) controls,
    // (d) main-rotor forces as offsets from trim.
    common::Figure fig;
    fig.title = "LQR + PI autopilot: " + which;
    fig.cols = 2;
    fig.AddSubplot("(a) positions", xl, "[m]")
        .AddSeries(t, col("x_e_m"), "x_e")
        .AddTarget(t, col("target_x_e_m"), "x_e target")
        .AddSeries(t, col("y_e_m"), "y_e")
        .AddTarget(t, col("target_y_e_m"), "y_e target")
        .AddSeries(t, col("z_e_m", -1.0), "altitude")
        .AddTarget(t, col("target_z_e_m", -1.0), "altitude target");
    fig.AddSubplot("(b) attitude", xl, "[deg]")
        .AddSeries(t, col("phi_deg"), "Phi")
        .AddSeries(t, col("theta_deg"), "Theta")
        .AddSeries(t, col("psi_deg"), "Psi");
    fig.AddSubplot("(c) controls", xl, "[deg]")
        .AddSeries(t, col("theta_0_deg"), "theta_0")
        .AddSeries(t, col("theta_1c_deg"), "theta_1c")
        .AddSeries(t, col("theta_1s_deg"), "theta_1s")
        .AddSeries(t, col("theta_0T_deg"), "theta_0T");
    auto& forces = fig.AddSubplot("(d) main-rotor forces, offset from trim", xl, "[kN]");
    for (const char* name : {"main_Fx_B_n", "main_Fy_B_n", "main_Fz_B_n"})
      forces.AddSeries(t, history.OffsetFromStart(name, 1e-3), name);
    common::RenderPng(fig, prefix + ".png");
    // Tracking errors, with the tolerance of the seed's 8 s completion where it applies.
    common::Figure err;
    err.title = "Tracking errors (flown - target)";
    const auto minus = [](std::vector<double> a, const std::vector<double>& b) {
      for (size_t i = 0; i < a.size(); ++i) a[i] -= b[i];
      return a;
    };
    err.AddSubplot("position error", xl, "[m]")
        .AddSeries(t, minus(col("x_e_m"), col("target_x_e_m")), "x_e")
        .AddSeries(t, minus(col("y_e_m"), col("target_y_e_m")), "y_e")
        .AddSeries(t, minus(col("z_e_m"), col("target_z_e_m")), "z_e");
    err.AddSubplot("heading error", xl, "[deg]")
        .AddSeries(t, minus(col("psi_deg"), col("target_psi_deg")), "Psi");
    common::RenderPng(err, prefix + "_errors.png");
    std::printf("wrote %s.png, %s_errors.png\n", prefix.c_str(), prefix.c_str());
  }
  return 0;
}

}  // namespace hfm::apps
