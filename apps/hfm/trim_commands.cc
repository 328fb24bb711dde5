// hfm trim / hfm sweep.
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "commands.h"
#include "common/error.h"
#include "common/units.h"
#include "common/csv_writer.h"
#include "common/plot.h"
#include "progress.h"

namespace hfm::apps {

void AddAircraftOptions(io::Command& c) {
  c.AddPath("aircraft", "aircraft file (e.g. examples/aircraft/sea_king_mk50.toml)").Required();
  c.AddDouble("altitude-m", "ISA altitude of the earth-frame origin [m]",
              common::Range::Closed(-500.0, 6000.0), 0.0);
  c.AddDouble("isa-offset-k", "ISA temperature deviation [K]", common::Range::Closed(-60.0, 60.0),
              0.0);
  c.AddDouble("azimuth-step-deg", "main-rotor azimuth per time step [deg] (seed Table 2)",
              common::Range::OpenClosed(0.0, 30.0), 1.0);
  c.AddEnum("integrator", "time integration method", {"rk4", "heun2", "ab2"}, "rk4");
}

vehicle::Environment ReadEnvironment(const io::ParsedArgs& args) {
  vehicle::Environment env;
  env.ground_altitude = args.GetDouble("altitude-m");
  env.temperature_offset = args.GetDouble("isa-offset-k");
  return env;
}

trim::TrimConfig ReadTrimConfig(const io::ParsedArgs& args) {
  trim::TrimConfig c;
  c.azimuth_step = sim::AzimuthStep::FromDegrees(args.GetDouble("azimuth-step-deg"));
  c.method = sim::ParseIntegrationMethod(args.GetString("integrator"));
  return c;
}

namespace {

void PrintTrim(const trim::TrimResult& r) {
  std::printf(
      "trim at %.2f m/s: theta_0 %.3f deg, theta_1c %.3f deg, theta_1s %.3f deg, "
      "Theta %.3f deg, Phi %.3f deg, theta_0T %.3f deg; main-rotor power %.1f kW, tail %.1f "
      "kW\n",
      r.condition.speed, common::RadToDeg(r.variables[0]), common::RadToDeg(r.variables[1]),
      common::RadToDeg(r.variables[2]), common::RadToDeg(r.variables[3]), common::RadToDeg(r.variables[4]),
      common::RadToDeg(r.variables[5]), r.main_rotor_power / 1e3, r.tail_rotor_power / 1e3);
  std::printf("  %s\n", r.message.c_str());
}

const std::vector<std::string> kTrimColumns = {
    "speed_mps",      "theta_0_deg",      "theta_1c_deg",     "theta_1s_deg",
    "pitch_attitude_deg", "roll_attitude_deg", "theta_0T_deg", "main_rotor_power_w",
    "tail_rotor_power_w", "main_rotor_thrust_n", "tail_rotor_thrust_n", "residual_force_n",
    "residual_moment_n_m", "converged"};

std::vector<double> TrimRow(const trim::TrimResult& r) {
  std::vector<double> row = {r.condition.speed};
  for (int i = 0; i < 6; ++i) row.push_back(common::RadToDeg(r.variables[i]));
  row.push_back(r.main_rotor_power);
  row.push_back(r.tail_rotor_power);
  row.push_back(r.main_rotor_thrust);
  row.push_back(r.tail_rotor_thrust);
  row.push_back(r.residual.head<3>().norm());
  row.push_back(r.residual.tail<3>().norm());
  row.push_back(r.converged ? 1.0 : 0.0);
  return row;
}

}  // namespace

trim::TrimResult TrimOrExit(const vehicle::Helicopter& h, const vehicle::Environment& env,
                            const trim::TrimCondition& condition, const trim::TrimConfig& config,
                            bool print_log) {
  const trim::TrimResult r = trim::CalcTrim(h, env, condition, config);
  if (print_log) {
    for (const auto& it : r.log)
      std::printf("  iteration %2d: |F| = %10.3f N, |M| = %10.3f N m\n", it.iteration,
                  it.force_error, it.moment_error);
  }
  PrintTrim(r);
  if (!r.converged) {
    std::fprintf(stderr, "hfm: trim failed: %s\n", r.message.c_str());
    std::exit(3);
  }
  return r;
}

void DeclareTrim(io::CommandSet& set) {
  io::Command& c = set.Add("trim", "Trim straight flight (Newton, seed eq. (5)-(8))");
  AddAircraftOptions(c);
  c.AddDouble("speed-mps", "ground speed along the heading [m/s]", common::Range::Closed(0.0, 90.0),
              0.0);
  c.AddDouble("climb-mps", "climb rate, positive up [m/s]", common::Range::Closed(-15.0, 15.0), 0.0);
  c.AddDouble("heading-deg", "heading [deg]", common::Range::Closed(-360.0, 360.0), 0.0);
  c.AddPath("out", "write the trim result as a one-row CSV file");
  c.AddFlag("log", "print the Newton iteration log");
}

int RunTrim(const io::ParsedArgs& args) {
  const vehicle::Helicopter h = vehicle::Helicopter::FromFile(args.GetString("aircraft"));
  trim::TrimCondition cond;
  cond.speed = args.GetDouble("speed-mps");
  cond.climb_rate = args.GetDouble("climb-mps");
  cond.heading = common::DegToRad(args.GetDouble("heading-deg"));
  const trim::TrimResult r =
      TrimOrExit(h, ReadEnvironment(args), cond, ReadTrimConfig(args), args.GetFlag("log"));
  if (auto out = args.GetOptionalString("out")) {
    common::CsvWriter csv(*out, kTrimColumns);
    csv.WriteRow(TrimRow(r));
    std::printf("wrote %s\n", out->c_str());
  }
  return 0;
}

void DeclareSweep(io::CommandSet& set) {
  io::Command& c = set.Add("sweep", "Trim over a range of speeds (controls, attitudes, power)");
  AddAircraftOptions(c);
  c.AddDouble("from-mps", "first speed [m/s]", common::Range::Closed(0.0, 90.0), 0.0);
  c.AddDouble("to-mps", "last speed [m/s]", common::Range::Closed(0.0, 90.0), 60.0);
  c.AddDouble("step-mps", "speed step [m/s]", common::Range::OpenClosed(0.0, 90.0), 5.0);
  c.AddPath("out", "CSV file of the sweep").Required();
  c.AddPath("plot", "PNG plot of the sweep");
}

int RunSweep(const io::ParsedArgs& args) {
  const vehicle::Helicopter h = vehicle::Helicopter::FromFile(args.GetString("aircraft"));
  const vehicle::Environment env = ReadEnvironment(args);
  const trim::TrimConfig config = ReadTrimConfig(args);
  const double from = args.GetDouble("from-mps"), to = args.GetDouble("to-mps"),
               step = args.GetDouble("step-mps");
  if (to < from) throw common::InputError("hfm sweep: --to-mps must not be less than --from-mps");
  common::CsvWriter csv(args.GetString("out"), kTrimColumns);
  ProgressReporter progress("sweep");
  trim::TrimResult previous;
  bool have_previous = false;
  std::vector<std::vector<double>> rows;
  const int n = static_cast<int>(std::floor((to - from) / step + 1e-9)) + 1;
  int failures = 0;
  for (int i = 0; i < n; ++i) {
    trim::TrimCondition cond;
    cond.speed = from + i * step;
    const trim::TrimResult r =
        trim::CalcTrim(h, env, cond, config, have_previous ? &previous : nullptr);
    PrintTrim(r);
    if (r.converged) {
      previous = r;
      have_previous = true;
    } else {
      ++failures;
    }
    rows.push_back(TrimRow(r));
    csv.WriteRow(rows.back());
    progress.Report(static_cast<double>(i + 1) / n);
  }
  progress.Done();
  std::printf("wrote %s\n", args.GetString("out").c_str());
  if (auto plot = args.GetOptionalString("plot")) {
    common::Figure fig;
    fig.title = "Sea King trim sweep (straight and level)";
    fig.cols = 2;
    const auto column = [&](int c, double scale = 1.0) {
      std::vector<double> v;
      for (const auto& r : rows) v.push_back(r[static_cast<size_t>(c)] * scale);
      return v;
    };
    const std::vector<double> speed = column(0);
    const std::string xl = "speed [m/s]";
    fig.AddSubplot("collective", xl, "[deg]")
        .AddSeries(speed, column(1), "theta_0")
        .AddSeries(speed, column(6), "theta_0T");
    fig.AddSubplot("cyclic", xl, "[deg]")
        .AddSeries(speed, column(2), "theta_1c")
        .AddSeries(speed, column(3), "theta_1s");
    fig.AddSubplot("attitude", xl, "[deg]")
        .AddSeries(speed, column(4), "pitch Theta")
        .AddSeries(speed, column(5), "roll Phi");
    fig.AddSubplot("power", xl, "[kW]")
        .AddSeries(speed, column(7, 1e-3), "main rotor")
        .AddSeries(speed, column(8, 1e-3), "tail rotor");
    fig.AddSubplot("thrust", xl, "[kN]")
        .AddSeries(speed, column(9, 1e-3), "main rotor")
        .AddSeries(speed, column(10, 1e-3), "tail rotor");
    fig.AddSubplot("trim residual", xl, "|F| [N], |M| [N m]")
        .AddSeries(speed, column(11), "|F|")
        .AddSeries(speed, column(12), "|M|");
    common::RenderPng(fig, *plot);
    std::printf("wrote %s\n", plot->c_str());
  }
  return failures == 0 ? 0 : 3;
}

}  // namespace hfm::apps
