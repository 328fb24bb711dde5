#include "common/finite.h"
#include "hfm/control/gain_schedule.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hfm/control/lqr.h"
#include "common/config_file.h"
#include "common/file_io.h"
#include "common/text.h"

namespace hfm::control {
namespace {

using common::AllFinite;

std::vector<std::string> Names(const VectorLayout& l) {
  std::vector<std::string> out;
  for (const auto& e : l.entries()) out.push_back(e.name);
  return out;
}

// A TOML list of floats, each of which reads back exactly.
template <typename V>
std::string List(const V& v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i)
    out += (i ? ", " : "") + common::FormatConfigNumber(v(i));
  return out + "]";
}

}  // namespace

GainSchedule::GainSchedule(VectorLayout states, VectorLayout controls,
                           std::vector<GainSchedulePoint> points)
    : states_(std::move(states)), controls_(std::move(controls)), points_(std::move(points)) {
  const int n = states_.size(), m = controls_.size();
  if (points_.empty()) throw std::invalid_argument("GainSchedule: needs at least one point");
  for (size_t i = 0; i < points_.size(); ++i) {
    const auto& p = points_[i];
    const std::string where = "GainSchedule: point " + std::to_string(i) + " ('" + p.label + "')";
    if (p.trim_state.size() != n || p.trim_controls.size() != m || p.K.rows() != m ||
        p.K.cols() != n)
      throw std::invalid_argument(
          where + ": expected trim_state " + std::to_string(n) + ", trim_controls " +
          std::to_string(m) + ", K " + std::to_string(m) + "x" + std::to_string(n) + "; got " +
          std::to_string(p.trim_state.size()) + ", " + std::to_string(p.trim_controls.size()) +
          ", " + std::to_string(p.K.rows()) + "x" + std::to_string(p.K.cols()));
    if (!std::isfinite(p.forward_speed) || !common::AllFinite(p.trim_state) ||
        !common::AllFinite(p.trim_controls) || !common::AllFinite(p.K))
      throw std::invalid_argument(where + " has non-finite values");
    if (i > 0 && !(p.forward_speed > points_[i - 1].forward_speed))
      throw std::invalid_argument(where + ": forward speed " + common::FormatDouble(p.forward_speed) +
                                  " m/s must be greater than the previous point's " +
                                  common::FormatDouble(points_[i - 1].forward_speed) + " m/s");
  }
}

int GainSchedule::FindNearestIndex(double forward_speed) const {
  if (!std::isfinite(forward_speed))
    throw std::invalid_argument("GainSchedule::FindNearestIndex: forward speed is not finite");
  int best = 0;
  double best_d = std::abs(points_[0].forward_speed - forward_speed);
  for (size_t i = 1; i < points_.size(); ++i) {
    const double d = std::abs(points_[i].forward_speed - forward_speed);
    if (d < best_d) {  // strict: ties keep the lower speed
      best = static_cast<int>(i);
      best_d = d;
    }
  }
  return best;
}

GainSchedule CalcGainSchedule(const std::vector<linear::LinearModel>& models,
                              const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                              const CareOptions& options) {
  if (models.empty()) throw std::invalid_argument("CalcGainSchedule: no linear models given");
  const auto state_names = Names(models[0].states());
  const auto control_names = Names(models[0].controls());
  std::vector<GainSchedulePoint> points;
  for (size_t i = 0; i < models.size(); ++i) {
    const auto& model = models[i];
    const std::string where = "CalcGainSchedule: model " + std::to_string(i) +
                              (model.description().empty() ? "" : " ('" + model.description() + "')");
    if (Names(model.states()) != state_names || Names(model.controls()) != control_names)
      throw std::invalid_argument(where + " has different state or control names from model 0");
    const auto V = model.trim().FindFlightCondition("forward_speed");
    if (!V)
      throw std::invalid_argument(where + " has no flight condition 'forward_speed' [m/s] to "
                                  "schedule on");
    const LqrResult lqr = CalcLqr(model.A(), model.B(), Q, R, options);
    if (lqr.status != CareStatus::kSuccess)
      throw std::invalid_argument(where + ": LQR design inaccurate: " + lqr.diagnostics);
    GainSchedulePoint p;
    p.label = model.description().empty() ? "V" + common::FormatDouble(*V) : model.description();
    p.forward_speed = *V;
    p.trim_state = model.trim().state;
    p.trim_controls = model.trim().controls;
    p.K = lqr.K;
    points.push_back(std::move(p));
  }
  std::stable_sort(points.begin(), points.end(),
                   [](const auto& a, const auto& b) { return a.forward_speed < b.forward_speed; });
  return GainSchedule(models[0].states(), models[0].controls(), std::move(points));
}

GainSchedule ParseGainScheduleConfig(const std::string& text, const std::string& source_name) {
  const auto doc = common::ConfigDocument::ParseString(text, source_name);
  const auto& head = doc.Section("gain_schedule");
  head.GetEnum("format", {"hfm-gain-schedule"});
  head.GetInt("version", 1, 1);
  const auto state_names = head.GetStringList("states");
  if (state_names.empty()) throw head.MakeError("states", "expected at least one state");
  const auto state_units = head.GetStringList("state_units", state_names.size());
  const auto control_names = head.GetStringList("controls");
  if (control_names.empty()) throw head.MakeError("controls", "expected at least one control");
  const auto control_units = head.GetStringList("control_units", control_names.size());
  VectorLayout states, controls;
  for (size_t i = 0; i < state_names.size(); ++i) {
    if (states.Find(state_names[i]))
      throw head.MakeError("states", "state '" + state_names[i] + "' appears twice");
    states.Add(state_names[i], state_units[i]);
  }
  for (size_t i = 0; i < control_names.size(); ++i) {
    if (controls.Find(control_names[i]))
      throw head.MakeError("controls", "control '" + control_names[i] + "' appears twice");
    controls.Add(control_names[i], control_units[i]);
  }
  const int n = states.size(), m = controls.size();
  const auto names = doc.SectionNames("point.");
  if (names.empty()) throw head.MakeSectionError("needs at least one [point.<label>] section");
  std::vector<GainSchedulePoint> points;
  for (size_t i = 0; i < names.size(); ++i) {
    const auto& s = doc.Section(names[i]);
    GainSchedulePoint p;
    p.label = names[i].substr(std::string("point.").size());
    p.forward_speed = s.GetDouble("forward_speed_m_per_s");
    if (i > 0 && !(p.forward_speed > points.back().forward_speed))
      throw s.MakeError("forward_speed_m_per_s",
                        "must be greater than the previous point's [" + names[i - 1] + "] (" +
                            common::FormatDouble(points.back().forward_speed) +
                            " m/s): speeds must increase strictly");
    const auto xs = s.GetDoubleList("trim_state", static_cast<size_t>(n));
    const auto us = s.GetDoubleList("trim_controls", static_cast<size_t>(m));
    p.trim_state = Eigen::Map<const Eigen::VectorXd>(xs.data(), n);
    p.trim_controls = Eigen::Map<const Eigen::VectorXd>(us.data(), m);
    p.K = s.GetMatrix("K", m, n);
    points.push_back(std::move(p));
  }
  doc.CheckAllConsumed();
  return GainSchedule(std::move(states), std::move(controls), std::move(points));
}

GainSchedule ReadGainScheduleFile(const std::string& path) {
  return ParseGainScheduleConfig(common::ReadTextFile(path), path);
}

std::string FormatGainScheduleConfig(const GainSchedule& schedule) {
  // TOML, written by hand to keep the points in speed order (a toml::table is sorted by key);
  // every number is written so that it reads back exactly (FormatConfigNumber).
  std::ostringstream os;
  os << "# hfm gain schedule: nearest forward speed wins; du = -K (x - x_ref)\n"
     << "[gain_schedule]\nformat = \"hfm-gain-schedule\"\nversion = 1\n";
  auto names = [&](const VectorLayout& l, bool units) {
    std::string out = "[";
    for (int i = 0; i < l.size(); ++i)
      out += (i ? ", " : "") + common::FormatConfigString(units ? l[i].unit : l[i].name);
    return out + "]";
  };
  os << "states = " << names(schedule.states(), false) << "\n";
  os << "state_units = " << names(schedule.states(), true) << "\n";
  os << "controls = " << names(schedule.controls(), false) << "\n";
  os << "control_units = " << names(schedule.controls(), true) << "\n";
  std::vector<std::string> labels;  // a table may appear only once
  int i = 0;
  for (const auto& p : schedule.points()) {
    std::string label = p.label;
    bool ok = !label.empty() && !std::isdigit(static_cast<unsigned char>(label[0]));
    for (char c : label) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
    if (!ok || std::find(labels.begin(), labels.end(), label) != labels.end())
      label = "p" + std::to_string(i);
    labels.push_back(label);
    os << "\n[point." << label << "]\n";
    os << "forward_speed_m_per_s = " << common::FormatConfigNumber(p.forward_speed) << "\n";
    os << "trim_state = " << List(p.trim_state) << "\n";
    os << "trim_controls = " << List(p.trim_controls) << "\n";
    os << "K = [";
    for (Eigen::Index r = 0; r < p.K.rows(); ++r)
      os << (r ? ",\n     " : "") << List(Eigen::VectorXd(p.K.row(r).transpose()));
    os << "]\n";
    ++i;
  }
  return os.str();
}

void WriteGainScheduleFile(const GainSchedule& schedule, const std::string& path) {
  common::WriteFileAtomically(path, FormatGainScheduleConfig(schedule));
}

}  // namespace hfm::control
