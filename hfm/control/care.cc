#include "common/finite.h"
#include "hfm/control/care.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "common/error.h"

namespace hfm::control {
namespace {

using Eigen::MatrixXcd;
using Eigen::MatrixXd;
using Eigen::VectorXcd;
using Eigen::VectorXd;
using cd = std::complex<double>;

std::string SizeText(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

void CheckSize(const char* name, const MatrixXd& M, Eigen::Index rows, Eigen::Index cols) {
  if (M.rows() != rows || M.cols() != cols) {
    throw std::invalid_argument(std::string("SolveCare: ") + name + " must be " +
                                SizeText(rows, cols) + " (expected), got " +
                                SizeText(M.rows(), M.cols()));
  }
}

using common::AllFinite;

void CheckFinite(const char* name, const MatrixXd& M) {
  if (!common::AllFinite(M))
    throw std::invalid_argument(std::string("SolveCare: ") + name + " has non-finite entries");
}

std::string FormatComplex(cd z) {
  std::ostringstream os;
  os.precision(6);
  os << z.real();
  if (z.imag() != 0.0) os << (z.imag() < 0 ? " - " : " + ") << std::abs(z.imag()) << "i";
  return os.str();
}

// Parlett-Reinsch balancing of A by powers of two: returns d with D^-1 A D better balanced.
VectorXd BalanceScaling(const MatrixXd& A) {
  const Eigen::Index n = A.rows();
  VectorXd d = VectorXd::Ones(n);
  MatrixXd M = A;
  bool converged = false;
  for (int sweep = 0; sweep < 100 && !converged; ++sweep) {
    converged = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = 0, r = 0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) continue;
        c += std::abs(M(j, i));
        r += std::abs(M(i, j));
      }
      if (c == 0.0 || r == 0.0) continue;
      double f = 1.0;
      const double s = c + r;
      while (c < r / 2.0) { c *= 2.0; r /= 2.0; f *= 2.0; }
      while (c >= r * 2.0) { c /= 2.0; r *= 2.0; f /= 2.0; }
      if ((c + r) < 0.95 * s) {
        converged = false;
        d(i) *= f;
        M.col(i) *= f;
        M.row(i) /= f;
      }
    }
  }
  return d;
}

// Smallest over largest singular value of a complex matrix.
double RelativeRankGap(const MatrixXcd& M) {
  Eigen::JacobiSVD<MatrixXcd> svd(M);
  const VectorXd& s = svd.singularValues();
  const double smax = s(0);
  if (smax == 0.0) return 0.0;
  return s(s.size() - 1) / smax;
}

}  // namespace

double CalcCareResidualNorm(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q,
                            const MatrixXd& R, const MatrixXd& P) {
  const MatrixXd G = B * R.ldlt().solve(B.transpose());
  return (A.transpose() * P + P * A - P * G * P + Q).norm();
}

MatrixXd SolveContinuousLyapunov(const MatrixXd& A, const MatrixXd& Q) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n)
    throw std::invalid_argument("SolveContinuousLyapunov: A must be square, got " +
                                SizeText(A.rows(), A.cols()));
  if (Q.rows() != n || Q.cols() != n)
    throw std::invalid_argument("SolveContinuousLyapunov: Q must be " + SizeText(n, n) +
                                " (expected), got " + SizeText(Q.rows(), Q.cols()));
  if (n == 0) return MatrixXd(0, 0);
  // A = U T U^*, T upper triangular. A real => A^T = A^*, so A^* X + X A = -Q becomes
  // T^* Y + Y T = F with Y = U^* X U, F = -U^* Q U. Column j of Y:
  //   (T^* + T_jj I) y_j = f_j - sum_{k<j} y_k T_kj   (T^* lower triangular).
  Eigen::ComplexSchur<MatrixXcd> schur(A.cast<cd>());
  const MatrixXcd& T = schur.matrixT();
  const MatrixXcd& U = schur.matrixU();
  const MatrixXcd F = -(U.adjoint() * Q.cast<cd>() * U);
  const MatrixXcd Tadj = T.adjoint();
  const double scale = std::max(A.norm(), std::numeric_limits<double>::min());
  MatrixXcd Y(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    VectorXcd rhs = F.col(j);
    for (Eigen::Index k = 0; k < j; ++k) rhs -= Y.col(k) * T(k, j);
    // Forward substitution with L = T^* + T_jj I.
    for (Eigen::Index i = 0; i < n; ++i) {
      cd sum = rhs(i);
      for (Eigen::Index k = 0; k < i; ++k) sum -= Tadj(i, k) * Y(k, j);
      const cd diag = Tadj(i, i) + T(j, j);
      if (std::abs(diag) <= 1e-14 * scale) {
        throw std::invalid_argument(
            "SolveContinuousLyapunov: A has eigenvalues " + FormatComplex(T(i, i)) + " and " +
            FormatComplex(T(j, j)) +
            " with lambda_i + conj(lambda_j) = 0, so A^T X + X A + Q = 0 has no unique "
            "solution");
      }
      Y(i, j) = sum / diag;
    }
  }
  const MatrixXd X = (U * Y * U.adjoint()).real();
  return X;
}

CareResult SolveCare(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                     const CareOptions& options) {
  const Eigen::Index n = A.rows();
  if (n == 0) throw std::invalid_argument("SolveCare: A is empty (need at least one state)");
  CheckSize("A", A, n, n);
  const Eigen::Index m = B.cols();
  if (m == 0) throw std::invalid_argument("SolveCare: B has no columns (need at least one control)");
  CheckSize("B", B, n, m);
  CheckSize("Q", Q, n, n);
  CheckSize("R", R, m, m);
  CheckFinite("A", A);
  CheckFinite("B", B);
  CheckFinite("Q", Q);
  CheckFinite("R", R);
  if (options.residual_tolerance <= 0 || options.max_newton_iterations < 0 ||
      options.rank_tolerance <= 0)
    throw std::invalid_argument(
        "SolveCare: options need residual_tolerance > 0, rank_tolerance > 0 and "
        "max_newton_iterations >= 0");

  // --- R symmetric positive definite, Q symmetric positive semi-definite.
  const double r_norm = R.norm();
  if ((R - R.transpose()).norm() > 1e-12 * std::max(r_norm, 1e-300))
    throw std::invalid_argument("SolveCare: R must be symmetric, got ||R - R^T|| = " +
                                std::to_string((R - R.transpose()).norm()));
  {
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(R);
    const double lmin = es.eigenvalues().minCoeff();
    const double lmax = es.eigenvalues().maxCoeff();
    if (!(lmax > 0) || lmin <= static_cast<double>(m) * 1e-14 * lmax) {
      std::ostringstream os;
      os << "SolveCare: R must be positive definite (non-singular); its eigenvalues range over ["
         << lmin << ", " << lmax << "], so R is " << (lmin < 0 ? "indefinite" : "singular")
         << "; give every control a positive weight";
      throw std::invalid_argument(os.str());
    }
  }
  const double q_norm = Q.norm();
  if ((Q - Q.transpose()).norm() > 1e-12 * std::max(q_norm, 1e-300))
    throw std::invalid_argument("SolveCare: Q must be symmetric, got ||Q - Q^T|| = " +
                                std::to_string((Q - Q.transpose()).norm()));
  {
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(Q);
    const double lmin = es.eigenvalues().minCoeff();
    if (lmin < -1e-12 * std::max(q_norm, 1e-300)) {
      std::ostringstream os;
      os << "SolveCare: Q must be positive semi-definite; its smallest eigenvalue is " << lmin;
      throw std::invalid_argument(os.str());
    }
  }

  // --- PBH tests on the closed right half plane eigenvalues of A.
  const Eigen::ComplexEigenSolver<MatrixXd> a_eig(A);
  const double a_scale = std::max(1.0, A.norm());
  for (Eigen::Index k = 0; k < n; ++k) {
    const cd lambda = a_eig.eigenvalues()(k);
    if (lambda.real() < -options.rank_tolerance * a_scale) continue;
    const MatrixXcd AmL = A.cast<cd>() - lambda * MatrixXcd::Identity(n, n);
    MatrixXcd ctrb(n, n + m);
    ctrb << AmL, B.cast<cd>();
    if (RelativeRankGap(ctrb.adjoint()) <= options.rank_tolerance) {
      throw std::invalid_argument(
          "SolveCare: (A, B) is not stabilisable: the eigenvalue " + FormatComplex(lambda) +
          " of A (Re >= 0) is uncontrollable (PBH test: rank [A - lambda I, B] < n); "
          "add an actuator that reaches this mode or remove the mode from the model");
    }
    MatrixXcd obsv(2 * n, n);
    obsv << AmL, Q.cast<cd>();
    if (RelativeRankGap(obsv) <= options.rank_tolerance) {
      throw std::invalid_argument(
          "SolveCare: (A, Q^1/2) is not detectable: the eigenvalue " + FormatComplex(lambda) +
          " of A (Re >= 0) is not seen by Q (PBH test: rank [A - lambda I; Q] < n); "
          "put a positive weight in Q on the states of this mode");
    }
  }

  // --- Hamiltonian, with a symplectic diagonal scaling T = diag(D, D^-1) from balancing A:
  // A' = D^-1 A D, G' = D^-1 G D^-1, Q' = D Q D, P = D^-1 P' D^-1.
  const MatrixXd G = B * R.llt().solve(B.transpose());
  const VectorXd d = BalanceScaling(A);
  const MatrixXd As = d.cwiseInverse().asDiagonal() * A * d.asDiagonal();
  const MatrixXd Gs = d.cwiseInverse().asDiagonal() * G * d.cwiseInverse().asDiagonal();
  const MatrixXd Qs = d.asDiagonal() * Q * d.asDiagonal();
  MatrixXd H(2 * n, 2 * n);
  H << As, -Gs, -Qs, -As.transpose();
  const Eigen::ComplexEigenSolver<MatrixXd> h_eig(H);
  if (h_eig.info() != Eigen::Success)
    throw std::runtime_error("SolveCare: eigen-decomposition of the Hamiltonian failed");
  const double h_scale = std::max(1.0, H.norm());
  std::vector<Eigen::Index> stable;
  for (Eigen::Index k = 0; k < 2 * n; ++k) {
    const cd lambda = h_eig.eigenvalues()(k);
    if (std::abs(lambda.real()) <= options.rank_tolerance * h_scale * 10.0) {
      throw std::invalid_argument(
          "SolveCare: the Hamiltonian has the eigenvalue " + FormatComplex(lambda) +
          " on the imaginary axis: (A, B) is not stabilisable or (A, Q^1/2) not detectable "
          "on the imaginary axis, so no stabilising solution exists");
    }
    if (lambda.real() < 0) stable.push_back(k);
  }
  COMMON_ASSERT(static_cast<Eigen::Index>(stable.size()) == n);
  MatrixXcd X(2 * n, n);
  for (Eigen::Index k = 0; k < n; ++k) X.col(k) = h_eig.eigenvectors().col(stable[k]);
  const MatrixXcd X1 = X.topRows(n);
  const MatrixXcd X2 = X.bottomRows(n);
  // P' = X2 X1^-1  <=>  X1^T P'^T = X2^T.
  const Eigen::PartialPivLU<MatrixXcd> lu(X1.transpose());
  MatrixXd Ps = lu.solve(X2.transpose()).transpose().real();
  Ps = 0.5 * (Ps + Ps.transpose()).eval();
  MatrixXd P = d.cwiseInverse().asDiagonal() * Ps * d.cwiseInverse().asDiagonal();
  P = 0.5 * (P + P.transpose()).eval();

  const double q_ref = q_norm > 0 ? q_norm : 1.0;
  auto residual = [&](const MatrixXd& X) {
    return (A.transpose() * X + X * A - X * G * X + Q).norm();
  };
  CareResult result;
  double res = common::AllFinite(P) ? residual(P) : std::numeric_limits<double>::infinity();
  result.hamiltonian_residual = res / q_ref;

  // --- Newton-Kleinman refinement; each step needs a stabilising current P.
  const MatrixXd BT = B.transpose();
  for (int it = 0; it < options.max_newton_iterations; ++it) {
    if (res / q_ref <= 1e-3 * options.residual_tolerance) break;
    const MatrixXd K = R.llt().solve(BT * P);
    const MatrixXd Ak = A - B * K;
    const Eigen::ComplexEigenSolver<MatrixXd> ak_eig(Ak, false);
    if (ak_eig.eigenvalues().real().maxCoeff() >= 0) break;
    MatrixXd Pn;
    try {
      Pn = SolveContinuousLyapunov(Ak, Q + K.transpose() * R * K);
    } catch (const std::invalid_argument&) {
      break;  // Lyapunov operator singular: keep the current P.
    }
    Pn = 0.5 * (Pn + Pn.transpose()).eval();
    const double res_n = residual(Pn);
    if (!(res_n < res)) break;
    P = Pn;
    res = res_n;
    ++result.newton_iterations;
  }

  result.P = P;
  result.residual_norm = res;
  result.relative_residual = res / q_ref;
  const Eigen::ComplexEigenSolver<MatrixXd> cl_eig(A - G * P, false);
  result.max_closed_loop_real_part = cl_eig.eigenvalues().real().maxCoeff();
  const bool ok = std::isfinite(res) && result.relative_residual <= options.residual_tolerance &&
                  result.max_closed_loop_real_part < 0;
  result.status = ok ? CareStatus::kSuccess : CareStatus::kInaccurate;
  std::ostringstream os;
  os << (ok ? "CARE solved" : "CARE solution inaccurate") << ": n = " << n << ", m = " << m
     << ", relative residual " << result.relative_residual << " (tolerance "
     << options.residual_tolerance << "), Hamiltonian start " << result.hamiltonian_residual
     << ", " << result.newton_iterations << " Newton-Kleinman step(s), max Re eig(A - BK) = "
     << result.max_closed_loop_real_part;
  result.diagnostics = os.str();
  return result;
}

}  // namespace hfm::control
