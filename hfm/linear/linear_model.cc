#include "common/finite.h"
#include "hfm/linear/linear_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "common/error.h"
#include "common/file_io.h"
#include "hfm/io/json.h"

namespace hfm::linear {
namespace {

using common::AllFinite;

std::string Size(Eigen::Index r, Eigen::Index c) {
  return std::to_string(r) + "x" + std::to_string(c);
}

void CheckMatrix(const char* name, const Eigen::MatrixXd& M, Eigen::Index rows, Eigen::Index cols,
                 const char* why) {
  if (M.rows() != rows || M.cols() != cols)
    throw std::invalid_argument(std::string("LinearModel: ") + name + " must be " +
                                Size(rows, cols) + " (" + why + "), got " +
                                Size(M.rows(), M.cols()));
  if (!common::AllFinite(M))
    throw std::invalid_argument(std::string("LinearModel: ") + name + " has non-finite entries");
}

void CheckVector(const char* name, const Eigen::VectorXd& v, Eigen::Index size, const char* why) {
  if (v.size() != size)
    throw std::invalid_argument(std::string("LinearModel: trim ") + name + " must have " +
                                std::to_string(size) + " entries (" + why + "), got " +
                                std::to_string(v.size()));
  if (!common::AllFinite(v))
    throw std::invalid_argument(std::string("LinearModel: trim ") + name +
                                " has non-finite entries");
}

}  // namespace

std::optional<double> TrimPoint::FindFlightCondition(const std::string& name) const {
  for (const auto& e : flight_condition)
    if (e.name == name) return e.value;
  return std::nullopt;
}

LinearModel::LinearModel(VectorLayout states, VectorLayout controls, Eigen::MatrixXd A,
                         Eigen::MatrixXd B, TrimPoint trim, std::string description)
    : LinearModel(std::move(states), std::move(controls), VectorLayout{}, std::move(A),
                  std::move(B), Eigen::MatrixXd(), Eigen::MatrixXd(), std::move(trim),
                  std::move(description)) {}

LinearModel::LinearModel(VectorLayout states, VectorLayout controls, VectorLayout outputs,
                         Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C,
                         Eigen::MatrixXd D, TrimPoint trim, std::string description)
    : states_(std::move(states)),
      controls_(std::move(controls)),
      outputs_(std::move(outputs)),
      A_(std::move(A)),
      B_(std::move(B)),
      C_(std::move(C)),
      D_(std::move(D)),
      trim_(std::move(trim)),
      description_(std::move(description)) {
  if (outputs_.size() == 0) {
    if (C_.size() == 0) C_.resize(0, states_.size());
    if (D_.size() == 0) D_.resize(0, controls_.size());
  }
  Validate();
}

void LinearModel::Validate() const {
  const int n = states_.size(), m = controls_.size(), p = outputs_.size();
  if (n == 0) throw std::invalid_argument("LinearModel: needs at least one state");
  CheckMatrix("A", A_, n, n, "states x states");
  CheckMatrix("B", B_, n, m, "states x controls");
  CheckMatrix("C", C_, p, n, "outputs x states");
  CheckMatrix("D", D_, p, m, "outputs x controls");
  CheckVector("state", trim_.state, n, "one per state");
  CheckVector("controls", trim_.controls, m, "one per control");
  if (p > 0 || trim_.outputs.size() > 0) CheckVector("outputs", trim_.outputs, p, "one per output");
  for (size_t i = 0; i < trim_.flight_condition.size(); ++i) {
    const auto& e = trim_.flight_condition[i];
    if (e.name.empty())
      throw std::invalid_argument("LinearModel: flight condition entry " + std::to_string(i) +
                                  " has no name");
    if (!std::isfinite(e.value))
      throw std::invalid_argument("LinearModel: flight condition '" + e.name +
                                  "' is not finite");
    for (size_t j = 0; j < i; ++j)
      if (trim_.flight_condition[j].name == e.name)
        throw std::invalid_argument("LinearModel: flight condition '" + e.name +
                                    "' appears twice");
  }
}

// ---------------------------------------------------------------------------------------

std::string ModeKindName(ModeKind kind) {
  switch (kind) {
    case ModeKind::kPhugoid: return "phugoid";
    case ModeKind::kShortPeriod: return "short period";
    case ModeKind::kHeaveSubsidence: return "heave subsidence";
    case ModeKind::kPitchSubsidence: return "pitch subsidence";
    case ModeKind::kSurgeSubsidence: return "surge subsidence";
    case ModeKind::kDutchRoll: return "Dutch roll";
    case ModeKind::kRollOscillation: return "roll oscillation";
    case ModeKind::kRollSubsidence: return "roll subsidence";
    case ModeKind::kYawSubsidence: return "yaw subsidence";
    case ModeKind::kSpiral: return "spiral";
    case ModeKind::kSideslipSubsidence: return "sideslip subsidence";
    case ModeKind::kHeading: return "heading (neutral)";
    case ModeKind::kPosition: return "position (neutral)";
    case ModeKind::kNeutral: return "neutral";
    case ModeKind::kUnidentified: return "unidentified";
  }
  return "unidentified";
}

namespace {

enum Rb { kU, kV, kW, kP, kQ, kR, kPhi, kTheta, kPsi, kNumRb };
constexpr std::array<const char*, kNumRb> kRbNames = {"u", "v", "w", "p", "q",
                                                       "r", "Phi", "Theta", "Psi"};

Mode Classify(const LinearModel& model, std::complex<double> lambda,
              const Eigen::VectorXcd& v, const std::array<std::optional<int>, kNumRb>& idx,
              const std::vector<int>& position_idx, double v_ref) {
  Mode mode;
  mode.eigenvalue = lambda.imag() < 0 ? std::conj(lambda) : lambda;
  const double mag = std::abs(lambda);
  mode.natural_frequency = mag;
  mode.damping_ratio = mag > 0 ? -lambda.real() / mag : 0.0;
  mode.stable = lambda.real() < 0 && mag >= 1e-6;
  mode.time_to_half_or_double = mag >= 1e-6 && lambda.real() != 0
                                    ? std::log(2.0) / std::abs(lambda.real())
                                    : std::numeric_limits<double>::infinity();
  const int n = model.num_states();
  const double rate_scale = std::max(mag, 0.1);
  Eigen::VectorXd scaled = Eigen::VectorXd::Zero(n);
  std::array<double, kNumRb> c{};
  bool any = false;
  for (int k = 0; k < kNumRb; ++k) {
    if (!idx[k]) continue;
    any = true;
    double a = std::abs(v(*idx[k]));
    if (k <= kW) a /= v_ref;
    else if (k <= kR) a /= rate_scale;
    c[k] = a * a;
    scaled(*idx[k]) = a * a;
  }
  const double total = std::accumulate(c.begin(), c.end(), 0.0);
  mode.content = total > 0 ? Eigen::VectorXd(scaled / total) : scaled;
  if (!any) {
    mode.kind = ModeKind::kUnidentified;
    return mode;
  }
  if (total > 0)
    for (double& x : c) x /= total;
  if (mag < 1e-6) {
    double pos = 0;
    for (int i : position_idx) pos += std::norm(v(i));
    const double all = v.squaredNorm();
    if (all > 0 && pos / all > 0.5) mode.kind = ModeKind::kPosition;
    else if (c[kPsi] > 0.5) mode.kind = ModeKind::kHeading;
    else mode.kind = ModeKind::kNeutral;
    return mode;
  }
  const bool oscillatory = std::abs(lambda.imag()) > 1e-9 * mag;
  const double lon = c[kU] + c[kW] + c[kQ] + c[kTheta];
  const double lat = c[kV] + c[kP] + c[kR] + c[kPhi] + c[kPsi];
  auto largest = [&](std::initializer_list<int> ks) {
    int best = *ks.begin();
    for (int k : ks)
      if (c[k] > c[best]) best = k;
    return best;
  };
  if (lon >= lat) {
    if (oscillatory) {
      mode.kind = (c[kU] + c[kTheta] > c[kW] + c[kQ]) ? ModeKind::kPhugoid
                                                      : ModeKind::kShortPeriod;
    } else {
      const int k = largest({kU, kW, kQ, kTheta});
      mode.kind = k == kW ? ModeKind::kHeaveSubsidence
                  : k == kU ? ModeKind::kSurgeSubsidence
                            : ModeKind::kPitchSubsidence;
    }
  } else {
    if (oscillatory) {
      mode.kind = (c[kV] + c[kR] + c[kPsi] > c[kP] + c[kPhi]) ? ModeKind::kDutchRoll
                                                              : ModeKind::kRollOscillation;
    } else {
      // p and Phi carry equal scaled content when Phi' ~ p, so roll subsidence and spiral
      // are told apart by speed: the spiral is the slow one (|lambda| < 0.3 1/s).
      const double roll = c[kP] + c[kPhi], yaw = c[kR] + c[kPsi];
      const bool slow = mag < 0.3;
      if (c[kV] > roll && c[kV] > yaw) mode.kind = ModeKind::kSideslipSubsidence;
      else if (slow && (c[kPhi] + c[kPsi] >= c[kP] + c[kR])) mode.kind = ModeKind::kSpiral;
      else if (roll >= yaw) mode.kind = ModeKind::kRollSubsidence;
      else mode.kind = ModeKind::kYawSubsidence;
    }
  }
  return mode;
}

}  // namespace

std::vector<Mode> CalcModes(const LinearModel& model) {
  std::array<std::optional<int>, kNumRb> idx;
  for (int k = 0; k < kNumRb; ++k) {
    idx[k] = model.states().Find(kRbNames[k]);
    if (!idx[k] && k >= kPhi) {  // also "phi", "theta", "psi" (the vehicle's spelling)
      std::string lower = kRbNames[k];
      lower[0] = static_cast<char>(lower[0] - 'A' + 'a');
      idx[k] = model.states().Find(lower);
    }
  }
  std::vector<int> position_idx;
  for (const char* name : {"x_e", "y_e", "z_e"})
    if (auto i = model.states().Find(name)) position_idx.push_back(*i);
  double v_ref = 10.0;
  if (auto V = model.trim().FindFlightCondition("forward_speed")) v_ref = std::max(v_ref, std::abs(*V));
  const Eigen::ComplexEigenSolver<Eigen::MatrixXd> es(model.A());
  std::vector<Mode> modes;
  const auto& ev = es.eigenvalues();
  for (Eigen::Index k = 0; k < ev.size(); ++k) {
    if (ev(k).imag() < 0) continue;  // keep one of each conjugate pair
    modes.push_back(Classify(model, ev(k), es.eigenvectors().col(k), idx, position_idx, v_ref));
  }
  std::stable_sort(modes.begin(), modes.end(), [](const Mode& a, const Mode& b) {
    return a.natural_frequency < b.natural_frequency;
  });
  return modes;
}

std::string FormatModes(const LinearModel& model, const std::vector<Mode>& modes) {
  std::ostringstream os;
  os << std::setw(26) << "eigenvalue [1/s]" << std::setw(12) << "omega_n" << std::setw(10)
     << "zeta" << std::setw(12) << "t_1/2|t_2" << "  mode (dominant states)\n";
  for (const auto& m : modes) {
    std::ostringstream ev;
    ev << std::setprecision(5) << m.eigenvalue.real();
    if (m.eigenvalue.imag() != 0) ev << " +- " << std::setprecision(5) << m.eigenvalue.imag() << "i";
    os << std::setw(26) << ev.str() << std::setw(12) << std::setprecision(4)
       << m.natural_frequency << std::setw(10) << std::setprecision(3) << m.damping_ratio
       << std::setw(12) << std::setprecision(4) << m.time_to_half_or_double << "  "
       << ModeKindName(m.kind)
       << (m.stable || m.natural_frequency < 1e-6 ? "" : " [unstable]") << " (";
    std::vector<int> order(static_cast<size_t>(m.content.size()));
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return m.content(a) > m.content(b); });
    for (int j = 0; j < std::min<int>(3, static_cast<int>(order.size())); ++j) {
      if (m.content(order[j]) < 0.05) break;
      os << (j ? ", " : "") << model.states()[order[j]].name << " "
         << static_cast<int>(std::lround(100 * m.content(order[j]))) << "%";
    }
    os << ")\n";
  }
  return os.str();
}

}  // namespace hfm::linear

// ---------------------------------------------------------------------------------------
// JSON files.

namespace hfm::linear {
namespace {

using io::JsonValue;

[[noreturn]] void Fail(const JsonValue& at, const std::string& message) {
  throw common::InputError(at.Where() + ": " + message);
}

void CheckKeys(const JsonValue& obj, const std::vector<std::string>& allowed,
               const std::string& what) {
  if (!obj.is_object()) Fail(obj, what + " must be a JSON object");
  for (const auto& m : obj.AsObject()) {
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == m.key;
    if (!ok) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
      Fail(m.value, "unknown key \"" + m.key + "\" in " + what + " (allowed: " + list + ")");
    }
  }
}

VectorLayout ReadLayout(const JsonValue& root, const char* key) {
  const JsonValue& list = root.At(key);
  if (!list.is_array()) Fail(list, std::string("\"") + key + "\" must be an array of {\"name\", \"unit\"}");
  VectorLayout layout;
  for (size_t i = 0; i < list.size(); ++i) {
    const JsonValue& e = list.At(i);
    CheckKeys(e, {"name", "unit", "description"}, std::string("\"") + key + "\" entry");
    const std::string& name = e.At("name").AsString();
    if (name.empty()) Fail(e, std::string("\"") + key + "\" entry " + std::to_string(i) + " has an empty name");
    if (layout.Find(name)) Fail(e, std::string("\"") + key + "\": name \"" + name + "\" appears twice");
    const std::string desc = e.Has("description") ? e.At("description").AsString() : "";
    layout.Add(name, e.At("unit").AsString(), desc);
  }
  return layout;
}

Eigen::MatrixXd ReadMatrix(const JsonValue& root, const char* key, int rows, int cols,
                           const char* row_what, const char* col_what) {
  const JsonValue& v = root.At(key);
  if (!v.is_array()) Fail(v, std::string("\"") + key + "\" must be an array of rows");
  // [] is accepted for a matrix with no rows or no columns.
  if (v.size() == 0 && (rows == 0 || cols == 0)) return Eigen::MatrixXd::Zero(rows, cols);
  if (static_cast<int>(v.size()) != rows)
    Fail(v, std::string("\"") + key + "\" has " + std::to_string(v.size()) + " rows, expected " +
                std::to_string(rows) + " (one per " + row_what + ")");
  for (size_t i = 0; i < v.size(); ++i) {
    const JsonValue& row = v.At(i);
    if (!row.is_array()) Fail(row, std::string("\"") + key + "\" row " + std::to_string(i) + " must be an array");
    if (static_cast<int>(row.size()) != cols)
      Fail(row, std::string("\"") + key + "\" row " + std::to_string(i) + " has " +
                    std::to_string(row.size()) + " columns, expected " + std::to_string(cols) +
                    " (one per " + col_what + ")");
  }
  return v.AsMatrix(rows, cols);
}

Eigen::VectorXd ReadVector(const JsonValue& obj, const char* key, int size, const char* what) {
  const JsonValue& v = obj.At(key);
  if (!v.is_array()) Fail(v, std::string("\"") + key + "\" must be an array of numbers");
  if (static_cast<int>(v.size()) != size)
    Fail(v, std::string("\"") + key + "\" has " + std::to_string(v.size()) + " entries, expected " +
                std::to_string(size) + " (one per " + what + ")");
  return v.AsVector(size);
}

JsonValue LayoutJson(const VectorLayout& layout) {
  JsonValue list = JsonValue::MakeArray();
  for (const auto& e : layout.entries()) {
    JsonValue o = JsonValue::MakeObject();
    o.Set("name", e.name);
    o.Set("unit", e.unit);
    if (!e.description.empty()) o.Set("description", e.description);
    list.PushBack(std::move(o));
  }
  return list;
}

JsonValue ToJson(const LinearModel& model) {
  JsonValue root = JsonValue::MakeObject();
  root.Set("format", "hfm-linear-model");
  root.Set("version", 1);
  if (!model.description().empty()) root.Set("description", model.description());
  root.Set("states", LayoutJson(model.states()));
  root.Set("controls", LayoutJson(model.controls()));
  if (model.has_outputs()) root.Set("outputs", LayoutJson(model.outputs()));
  root.Set("A", JsonValue::FromMatrix(model.A()));
  root.Set("B", JsonValue::FromMatrix(model.B()));
  if (model.has_outputs()) {
    root.Set("C", JsonValue::FromMatrix(model.C()));
    root.Set("D", JsonValue::FromMatrix(model.D()));
  }
  JsonValue trim = JsonValue::MakeObject();
  trim.Set("state", JsonValue::FromVector(model.trim().state));
  trim.Set("controls", JsonValue::FromVector(model.trim().controls));
  if (model.has_outputs()) trim.Set("outputs", JsonValue::FromVector(model.trim().outputs));
  JsonValue fc = JsonValue::MakeArray();
  for (const auto& e : model.trim().flight_condition) {
    JsonValue o = JsonValue::MakeObject();
    o.Set("name", e.name);
    o.Set("unit", e.unit);
    o.Set("value", e.value);
    fc.PushBack(std::move(o));
  }
  trim.Set("flight_condition", std::move(fc));
  root.Set("trim", std::move(trim));
  return root;
}

}  // namespace

LinearModel ParseLinearModelJson(const std::string& text, const std::string& source_name) {
  const JsonValue root = io::ParseJson(text, source_name);
  CheckKeys(root, {"format", "version", "description", "states", "controls", "outputs", "A", "B",
                   "C", "D", "trim"},
            "the linear model");
  const JsonValue& format = root.At("format");
  if (!format.is_string() || format.AsString() != "hfm-linear-model")
    Fail(format, "\"format\" must be \"hfm-linear-model\"");
  const JsonValue& version = root.At("version");
  if (!version.is_number() || version.AsDouble() != 1.0)
    Fail(version, "unsupported \"version\" (this reader knows version 1)");
  const std::string description = root.Has("description") ? root.At("description").AsString() : "";
  VectorLayout states = ReadLayout(root, "states");
  VectorLayout controls = ReadLayout(root, "controls");
  if (states.size() == 0) Fail(root.At("states"), "\"states\" must not be empty");
  const bool has_outputs = root.Has("outputs");
  VectorLayout outputs = has_outputs ? ReadLayout(root, "outputs") : VectorLayout{};
  if (!has_outputs) {
    for (const char* k : {"C", "D"})
      if (root.Has(k))
        Fail(root.At(k), std::string("\"") + k + "\" given without \"outputs\" naming its rows");
  }
  const int n = states.size(), m = controls.size(), p = outputs.size();
  Eigen::MatrixXd A = ReadMatrix(root, "A", n, n, "state", "state");
  Eigen::MatrixXd B = ReadMatrix(root, "B", n, m, "state", "control");
  Eigen::MatrixXd C, D;
  if (has_outputs) {
    C = ReadMatrix(root, "C", p, n, "output", "state");
    D = ReadMatrix(root, "D", p, m, "output", "control");
  }
  const JsonValue& tj = root.At("trim");
  CheckKeys(tj, {"state", "controls", "outputs", "flight_condition"}, "\"trim\"");
  TrimPoint trim;
  trim.state = ReadVector(tj, "state", n, "state");
  trim.controls = ReadVector(tj, "controls", m, "control");
  if (has_outputs) trim.outputs = ReadVector(tj, "outputs", p, "output");
  else if (tj.Has("outputs")) Fail(tj.At("outputs"), "\"outputs\" given without model outputs");
  if (tj.Has("flight_condition")) {
    const JsonValue& fc = tj.At("flight_condition");
    if (!fc.is_array()) Fail(fc, "\"flight_condition\" must be an array of {name, unit, value}");
    for (size_t i = 0; i < fc.size(); ++i) {
      const JsonValue& e = fc.At(i);
      CheckKeys(e, {"name", "unit", "value"}, "\"flight_condition\" entry");
      FlightConditionEntry entry{e.At("name").AsString(), e.At("unit").AsString(),
                                 e.At("value").AsDouble()};
      for (const auto& prev : trim.flight_condition)
        if (prev.name == entry.name) Fail(e, "flight condition \"" + entry.name + "\" appears twice");
      trim.flight_condition.push_back(std::move(entry));
    }
  }
  if (has_outputs)
    return LinearModel(std::move(states), std::move(controls), std::move(outputs), std::move(A),
                       std::move(B), std::move(C), std::move(D), std::move(trim), description);
  return LinearModel(std::move(states), std::move(controls), std::move(A), std::move(B),
                     std::move(trim), description);
}

LinearModel ReadLinearModelFile(const std::string& path) {
  return ParseLinearModelJson(common::ReadTextFile(path), path);
}

std::string FormatLinearModelJson(const LinearModel& model) {
  return io::WriteJson(ToJson(model), 2) + "\n";
}

void WriteLinearModelFile(const LinearModel& model, const std::string& path) {
  io::WriteJsonFileAtomically(path, ToJson(model), 2);
}

}  // namespace hfm::linear
