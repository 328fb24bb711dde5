// The LQR result file (`hfm lqr --out`): an LQR design at full precision, for MATLAB's
// jsondecode and Python's json.load. JSON through nlohmann::json:
//
//   {
//     "format": "hfm-lqr-result",             // required, exactly this
//     "version": 1,                           // required, 1
//     "description": "Sea King, 10 m/s",      // optional: the linear model's description
//     "states":   [{"name": "u", "unit": "m/s"}, ...],        // n entries, from the model
//     "controls": [{"name": "theta_0", "unit": "rad"}, ...],  // m entries, from the model
//     "K": [[...], ...],   // m rows (controls) of n numbers: du = -K dx, in the units above
//     "P": [[...], ...],   // n x n, the Riccati solution (seed eq. (23); LqrResult::S)
//     "Q": [[...], ...],   // n x n state weight
//     "R": [[...], ...],   // m x m control weight
//     "closed_loop_eigenvalues": [[re, im], ...],   // n pairs, eig(A - B K) [1/s]
//     "relative_residual": 1.2e-15,   // ||A^T P + P A - P B R^-1 B^T P + Q||_F / ||Q||_F
//     "status": "success",            // "success" or "inaccurate" (CareStatus)
//     "diagnostics": "..."            // SolveCare's summary line
//   }
//
// Every eigenvalue of A - B K is listed (conjugates included), as the solver returned it.
// Numbers are written as the shortest text that reads back as the same double, so a file
// read back is bitwise equal to what was written. The reader checks format, version, keys
// (unknown keys are errors), sizes against the state and control lists and finiteness, and
// throws common::InputError naming the file and the key.
#pragma once

#include <string>

#include <Eigen/Core>

#include "hfm/control/lqr.h"
#include "hfm/core/vector_layout.h"
#include "hfm/linear/linear_model.h"

namespace hfm::control {

/// What an LQR result file holds.
struct LqrFileContents {
  std::string description;  ///< The linear model's description ("" if none).
  VectorLayout states;      ///< Names and units of the n states (model order).
  VectorLayout controls;    ///< Names and units of the m controls.
  Eigen::MatrixXd K;        ///< m x n.
  Eigen::MatrixXd P;        ///< n x n.
  Eigen::MatrixXd Q;        ///< n x n.
  Eigen::MatrixXd R;        ///< m x m.
  Eigen::VectorXcd closed_loop_eigenvalues;  ///< n entries [1/s].
  double relative_residual{};
  CareStatus status{CareStatus::kSuccess};
  std::string diagnostics;
};

/// The file's JSON text. `Q` and `R` are the weights `result` was designed with; `model`
/// gives the names and units. Throws std::invalid_argument if the sizes of result, Q, R and
/// model disagree or a number is not finite.
std::string FormatLqrResultJson(const LqrResult& result, const linear::LinearModel& model,
                                const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);
/// FormatLqrResultJson written with common::WriteFileAtomically.
void WriteLqrResultFile(const LqrResult& result, const linear::LinearModel& model,
                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                        const std::string& path);

/// Parses the text of an LQR result file; `source_name` names it in errors.
LqrFileContents ParseLqrResultJson(const std::string& text, const std::string& source_name);
LqrFileContents ReadLqrResultFile(const std::string& path);

}  // namespace hfm::control
