#include "hfm/control/lqr_file.h"

#include <stdexcept>

#include <nlohmann/json.hpp>

#include "common/file_io.h"

namespace hfm::control {
namespace {

nlohmann::ordered_json Layout(const VectorLayout& layout) {
  nlohmann::ordered_json entries = nlohmann::ordered_json::array();
  for (int i = 0; i < layout.size(); ++i)
    entries.push_back({{"name", layout[i].name}, {"unit", layout[i].unit}});
  return entries;
}

nlohmann::ordered_json Rows(const Eigen::MatrixXd& M) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) row.push_back(M(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace

void WriteLqrResultFile(const LqrResult& result, const linear::LinearModel& model,
                        const std::string& path) {
  const Eigen::Index n = model.num_states(), m = model.num_controls();
  if (result.K.rows() != m || result.K.cols() != n || result.S.rows() != n || result.S.cols() != n)
    throw std::invalid_argument(
        "WriteLqrResultFile: K is " + std::to_string(result.K.rows()) + " x " +
        std::to_string(result.K.cols()) + " and P " + std::to_string(result.S.rows()) + " x " +
        std::to_string(result.S.cols()) + "; expected K " + std::to_string(m) + " x " +
        std::to_string(n) + " and P " + std::to_string(n) + " x " + std::to_string(n) +
        " for the model");
  nlohmann::ordered_json eigenvalues = nlohmann::ordered_json::array();
  for (const auto& ev : result.closed_loop_eigenvalues)
    eigenvalues.push_back({{"real", ev.real()}, {"imag", ev.imag()}});
  const nlohmann::ordered_json j = {{"format", "hfm-lqr-result"},
                            {"version", 1},
                            {"states", Layout(model.states())},
                            {"controls", Layout(model.controls())},
                            {"K", Rows(result.K)},
                            {"P", Rows(result.S)},
                            {"closed_loop_eigenvalues", eigenvalues},
                            {"relative_residual", result.relative_residual},
                            {"diagnostics", result.diagnostics}};
  common::WriteFileAtomically(path, j.dump(2) + "\n");
}

}  // namespace hfm::control
