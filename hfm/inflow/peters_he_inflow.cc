#include "hfm/inflow/peters_he_inflow.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "common/error.h"

namespace hfm::inflow {

namespace {

constexpr double kSkewCoupling = 15.0 * common::kPi / 64.0;  // L_31 = -L_13 = kSkewCoupling * X

void CheckInput(const PetersHeInput& in, const char* where) {
  if (!std::isfinite(in.lambda_free) || !std::isfinite(in.C_T) || !std::isfinite(in.C_1s) ||
      !std::isfinite(in.C_1c) || !std::isfinite(in.mu)) {
    std::ostringstream os;
    os << "PetersHeInflow::" << where << ": non-finite input (mu = " << in.mu
       << ", lambda_free = " << in.lambda_free << ", C_T = " << in.C_T << ", C_1s = " << in.C_1s
       << ", C_1c = " << in.C_1c << "), expected finite values";
    throw std::invalid_argument(os.str());
  }
  if (!(in.mu >= 0.0)) {
    std::ostringstream os;
    os << "PetersHeInflow::" << where << ": mu = " << in.mu
       << ", expected >= 0 (in-plane airspeed / (Omega R) in the hub-wind frame, whose x axis "
          "points downwind)";
    throw std::invalid_argument(os.str());
  }
}

}  // namespace

PetersHeInflow::PetersHeInflow(PetersHeConfig config) : config_(config) {
  if (!(config_.max_wake_skew >= 0.0 && config_.max_wake_skew <= common::kPi / 2.0)) {
    std::ostringstream os;
    os << "PetersHeConfig.max_wake_skew = " << config_.max_wake_skew
       << " rad, expected in [0, pi/2] (beyond edgewise flow the influence coefficient "
          "2 (1 - tan^2(chi/2)) turns negative)";
    throw std::invalid_argument(os.str());
  }
  m0_ = config_.apparent_mass == ApparentMass::kPetersHe ? kApparentMassPetersHe
                                                         : kApparentMassPittPeters;
}

PetersHeMassFlow PetersHeInflow::CalcMassFlow(const PetersHeInput& in, double lambda_0) const {
  const double lambda = in.lambda_free + lambda_0;
  const double mu2 = in.mu * in.mu;
  const double V_T_raw = std::sqrt(mu2 + lambda * lambda);
  PetersHeMassFlow f;
  f.V_T = std::max(V_T_raw, kMinMassFlow);
  f.V = std::max((mu2 + lambda * (lambda + lambda_0)) / f.V_T, kMinMassFlow);
  const double chi = V_T_raw > 0.0 ? std::atan2(in.mu, lambda) : 0.0;
  f.chi = std::clamp(chi, 0.0, config_.max_wake_skew);
  return f;
}

Eigen::Matrix3d PetersHeInflow::CalcInfluenceMatrix(double chi) {
  const double X = std::tan(0.5 * chi);
  const double X2 = X * X;
  Eigen::Matrix3d L;
  L << 0.5, 0.0, -kSkewCoupling * X,
       0.0, 2.0 * (1.0 + X2), 0.0,
       kSkewCoupling * X, 0.0, 2.0 * (1.0 - X2);
  return L;
}

Eigen::Vector3d PetersHeInflow::CalcStateDerivatives(const PetersHeInput& in,
                                                     const Eigen::Vector3d& x) const {
  CheckInput(in, "CalcStateDerivatives");
  const PetersHeMassFlow f = CalcMassFlow(in, x[0]);
  const double X = std::tan(0.5 * f.chi);
  const double X2 = X * X;
  const double a = kSkewCoupling * X;
  // L^-1 in closed form: the (0, 2) block [[1/2, -a], [a, s]] has determinant s/2 + a^2 > 0
  // for X <= 1; the sine row decouples.
  const double s = 2.0 * (1.0 - X2);
  const double inv_det = 1.0 / (0.5 * s + a * a);
  const double y0 = (s * x[0] + a * x[2]) * inv_det;
  const double y1 = x[1] / (2.0 * (1.0 + X2));
  const double y2 = (-a * x[0] + 0.5 * x[2]) * inv_det;
  return {(in.C_T - f.V_T * y0) / m0_, (in.C_1s - f.V * y1) / kApparentMassHarmonic,
          (in.C_1c - f.V * y2) / kApparentMassHarmonic};
}

Eigen::Vector3d PetersHeInflow::CalcSteadyState(const PetersHeInput& in) const {
  CheckInput(in, "CalcSteadyState");
  // Residual of the lambda_0 row of x = L [V]^-1 C; continuous in lambda_0 (floors use max).
  auto residual = [&](double l0) {
    const PetersHeMassFlow f = CalcMassFlow(in, l0);
    const double a = kSkewCoupling * std::tan(0.5 * f.chi);
    return l0 - (0.5 * in.C_T / f.V_T - a * in.C_1c / f.V);
  };
  // The right-hand side is bounded (floors), so a sign change exists: bracket it by expanding
  // around the momentum-theory guess, then refine with Newton steps kept inside the bracket.
  const double guess = std::copysign(std::sqrt(0.5 * std::abs(in.C_T)), in.C_T);
  double step = std::max(std::abs(guess), 1e-3);
  double lo = guess - step, hi = guess + step;
  double f_lo = residual(lo), f_hi = residual(hi);
  for (int k = 0; f_lo > 0.0 && k < 200; ++k) {
    hi = lo;
    f_hi = f_lo;
    step *= 2.0;
    lo -= step;
    f_lo = residual(lo);
  }
  for (int k = 0; f_hi < 0.0 && k < 200; ++k) {
    lo = hi;
    f_lo = f_hi;
    step *= 2.0;
    hi += step;
    f_hi = residual(hi);
  }
  COMMON_ASSERT(f_lo <= 0.0 && f_hi >= 0.0);
  double l0 = std::clamp(guess, lo, hi);
  for (int iter = 0; iter < 200; ++iter) {
    const double r = residual(l0);
    if (r == 0.0) break;
    if (r < 0.0) lo = l0; else hi = l0;
    if (hi - lo <= 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(l0)))
      break;
    const double h = 1e-7 * std::max(std::abs(l0), 1e-3);
    const double drdl = (residual(l0 + h) - residual(l0 - h)) / (2.0 * h);
    double next = drdl > 0.0 ? l0 - r / drdl : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - l0) <= 1e-16 * std::max(1.0, std::abs(l0))) {
      l0 = next;
      break;
    }
    l0 = next;
  }
  const PetersHeMassFlow f = CalcMassFlow(in, l0);
  const double X = std::tan(0.5 * f.chi);
  const double a = kSkewCoupling * X;
  return {l0, 2.0 * (1.0 + X * X) * in.C_1s / f.V,
          a * in.C_T / f.V_T + 2.0 * (1.0 - X * X) * in.C_1c / f.V};
}

}  // namespace hfm::inflow
