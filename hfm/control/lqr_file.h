// The LQR result file (hfm lqr --out): JSON, format "hfm-lqr-result", version 1, at full
// precision (every number reads back as the same double):
//
//   {
//     "format": "hfm-lqr-result", "version": 1,
//     "states":   [{"name": "u", "unit": "m/s"}, ...],          // n, from the linear model
//     "controls": [{"name": "theta_0", "unit": "rad"}, ...],    // m
//     "K": [[...n numbers...], ...m rows...],                    // du = -K dx
//     "P": [[...n numbers...], ...n rows...],                    // Riccati solution, eq. (23)
//     "closed_loop_eigenvalues": [{"real": -0.4, "imag": 1.6}, ...],  // eig(A - B K) [1/s]
//     "relative_residual": 1e-13,                                // ||CARE residual|| / ||Q||
//     "diagnostics": "..."
//   }
#pragma once

#include <string>

#include "hfm/control/lqr.h"
#include "hfm/linear/linear_model.h"

namespace hfm::control {

/// Writes `result` for `model` to `path` (atomically). Throws std::invalid_argument if the
/// sizes of K and P do not match the model; common::InputError if the file cannot be written.
void WriteLqrResultFile(const LqrResult& result, const linear::LinearModel& model,
                        const std::string& path);

}  // namespace hfm::control
