#include "hfm/control/lqr_file.h"

#include <cmath>
#include <stdexcept>

#include "common/error.h"
#include "common/file_io.h"
#include "hfm/linear/json_support.h"

namespace hfm::control {
namespace {

using linear::json_support::Json;

constexpr const char* kFormat = "hfm-lqr-result";
constexpr int kVersion = 1;

const char* StatusName(CareStatus s) {
  switch (s) {
    case CareStatus::kSuccess: return "success";
    case CareStatus::kInaccurate: return "inaccurate";
  }
  return "inaccurate";
}

void CheckSize(const char* name, const Eigen::MatrixXd& M, Eigen::Index rows, Eigen::Index cols) {
  if (M.rows() != rows || M.cols() != cols)
    throw std::invalid_argument(std::string("FormatLqrResultJson: ") + name + " must be " +
                                std::to_string(rows) + " x " + std::to_string(cols) + ", got " +
                                std::to_string(M.rows()) + " x " + std::to_string(M.cols()));
}

}  // namespace

std::string FormatLqrResultJson(const LqrResult& result, const linear::LinearModel& model,
                                const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  using linear::json_support::LayoutJson;
  using linear::json_support::MatrixJson;
  const int n = model.num_states(), m = model.num_controls();
  CheckSize("K", result.K, m, n);
  CheckSize("P (LqrResult::S)", result.S, n, n);
  CheckSize("Q", Q, n, n);
  CheckSize("R", R, m, m);
  if (result.closed_loop_eigenvalues.size() != n)
    throw std::invalid_argument("FormatLqrResultJson: closed_loop_eigenvalues must have " +
                                std::to_string(n) + " entries, got " +
                                std::to_string(result.closed_loop_eigenvalues.size()));
  Json root = Json::object();
  root["format"] = kFormat;
  root["version"] = kVersion;
  if (!model.description().empty()) root["description"] = model.description();
  root["states"] = LayoutJson(model.states());
  root["controls"] = LayoutJson(model.controls());
  root["K"] = MatrixJson(result.K, "K");
  root["P"] = MatrixJson(result.S, "P");
  root["Q"] = MatrixJson(Q, "Q");
  root["R"] = MatrixJson(R, "R");
  Eigen::MatrixXd ev(n, 2);
  ev.col(0) = result.closed_loop_eigenvalues.real();
  ev.col(1) = result.closed_loop_eigenvalues.imag();
  root["closed_loop_eigenvalues"] = MatrixJson(ev, "closed_loop_eigenvalues");
  if (!std::isfinite(result.relative_residual))
    throw std::invalid_argument("FormatLqrResultJson: relative_residual is not finite");
  root["relative_residual"] = result.relative_residual;
  root["status"] = StatusName(result.status);
  root["diagnostics"] = result.diagnostics;
  return linear::json_support::Dump(root);
}

void WriteLqrResultFile(const LqrResult& result, const linear::LinearModel& model,
                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                        const std::string& path) {
  common::WriteFileAtomically(path, FormatLqrResultJson(result, model, Q, R));
}

LqrFileContents ParseLqrResultJson(const std::string& text, const std::string& source_name) {
  const Json root = linear::json_support::Parse(text, source_name);
  const linear::json_support::Reader in(source_name);
  in.CheckKeys(root, {"format", "version", "description", "states", "controls", "K", "P", "Q",
                      "R", "closed_loop_eigenvalues", "relative_residual", "status",
                      "diagnostics"},
               "the LQR result");
  in.CheckFormat(root, kFormat, kVersion);
  LqrFileContents out;
  if (root.contains("description")) out.description = in.String(root, "description", "the file");
  out.states = in.Layout(root, "states");
  out.controls = in.Layout(root, "controls");
  if (out.states.size() == 0) in.Fail("\"states\" must not be empty");
  const int n = out.states.size(), m = out.controls.size();
  out.K = in.Matrix(root, "K", m, n, "controls x states");
  out.P = in.Matrix(root, "P", n, n, "states x states");
  out.Q = in.Matrix(root, "Q", n, n, "states x states");
  out.R = in.Matrix(root, "R", m, m, "controls x controls");
  const Eigen::MatrixXd ev =
      in.Matrix(root, "closed_loop_eigenvalues", n, 2, "one [re, im] per state");
  out.closed_loop_eigenvalues.resize(n);
  for (int i = 0; i < n; ++i) out.closed_loop_eigenvalues(i) = {ev(i, 0), ev(i, 1)};
  out.relative_residual = in.Number(root, "relative_residual", "the file");
  const std::string status = in.String(root, "status", "the file");
  if (status == "success") out.status = CareStatus::kSuccess;
  else if (status == "inaccurate") out.status = CareStatus::kInaccurate;
  else in.Fail("\"status\" must be \"success\" or \"inaccurate\", got \"" + status + "\"");
  out.diagnostics = root.contains("diagnostics") ? in.String(root, "diagnostics", "the file") : "";
  return out;
}

LqrFileContents ReadLqrResultFile(const std::string& path) {
  return ParseLqrResultJson(common::ReadTextFile(path), path);
}

}  // namespace hfm::control
