// Test support for the Method of Manufactured Solutions (Roache, "Code verification by the
// method of manufactured solutions", J. Fluids Eng. 124, 2002; Salari & Knupp, SAND2000-1444;
// Roy, Nelson, Smith & Ober, Int. J. Numer. Meth. Fluids 44, 2004): a smooth analytic flow
// q(t, x) and the source S = dW/dt + div(F_c - F_v) that makes it an exact solution of the
// compressible Navier-Stokes equations dW/dt + div(F_c - F_v) = S.
//
// The source is computed pointwise by forward-mode automatic differentiation with nested dual
// numbers (Jet<Jet<double, 4>, 4>): the inner level gives the first derivatives that the
// viscous flux needs (grad u, grad T), the outer level differentiates the fluxes once more
// (divergence, d/dt). This is a path independent of the solver's discrete operators: nothing
// here calls hmb/numerics except the Primitive struct and the gas constants, and the
// constitutive laws (Stokes hypothesis, Fourier, Sutherland) are written out again below.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "common/units.h"
#include "hmb/numerics/gas.h"

namespace hmb::test::mms {

using common::kPi;

// ---------------------------------------------------------------------------------------------
// Forward-mode dual number with N partial derivatives; T = double or a Jet itself (nesting
// gives exact higher derivatives: Jet<Jet<double, N>, N> carries all second derivatives).
template <class T, int N>
struct Jet {
  T v{};                 // value
  std::array<T, N> d{};  // partial derivatives

  Jet() : v(0.0) { d.fill(T(0.0)); }
  Jet(double c) : v(c) { d.fill(T(0.0)); }  // NOLINT: constants convert implicitly
  /// Independent variable number `seed` with value `value`.
  Jet(const T& value, int seed) : v(value) {
    d.fill(T(0.0));
    d[static_cast<std::size_t>(seed)] = T(1.0);
  }
};

template <class T, int N>
Jet<T, N> operator-(const Jet<T, N>& a) {
  Jet<T, N> r;
  r.v = -a.v;
  for (int i = 0; i < N; ++i) r.d[i] = -a.d[i];
  return r;
}
template <class T, int N>
Jet<T, N> operator+(const Jet<T, N>& a, const Jet<T, N>& b) {
  Jet<T, N> r;
  r.v = a.v + b.v;
  for (int i = 0; i < N; ++i) r.d[i] = a.d[i] + b.d[i];
  return r;
}
template <class T, int N>
Jet<T, N> operator-(const Jet<T, N>& a, const Jet<T, N>& b) {
  return a + (-b);
}
template <class T, int N>
Jet<T, N> operator*(const Jet<T, N>& a, const Jet<T, N>& b) {
  Jet<T, N> r;
  r.v = a.v * b.v;
  for (int i = 0; i < N; ++i) r.d[i] = a.d[i] * b.v + a.v * b.d[i];
  return r;
}
template <class T, int N>
Jet<T, N> operator/(const Jet<T, N>& a, const Jet<T, N>& b) {
  Jet<T, N> r;
  r.v = a.v / b.v;
  for (int i = 0; i < N; ++i) r.d[i] = (a.d[i] - r.v * b.d[i]) / b.v;
  return r;
}
// Mixed with double constants.
template <class T, int N>
Jet<T, N> operator+(const Jet<T, N>& a, double c) {
  Jet<T, N> r = a;
  r.v = a.v + c;
  return r;
}
template <class T, int N>
Jet<T, N> operator+(double c, const Jet<T, N>& a) {
  return a + c;
}
template <class T, int N>
Jet<T, N> operator-(const Jet<T, N>& a, double c) {
  return a + (-c);
}
template <class T, int N>
Jet<T, N> operator-(double c, const Jet<T, N>& a) {
  return (-a) + c;
}
template <class T, int N>
Jet<T, N> operator*(const Jet<T, N>& a, double c) {
  Jet<T, N> r;
  r.v = a.v * c;
  for (int i = 0; i < N; ++i) r.d[i] = a.d[i] * c;
  return r;
}
template <class T, int N>
Jet<T, N> operator*(double c, const Jet<T, N>& a) {
  return a * c;
}
template <class T, int N>
Jet<T, N> operator/(const Jet<T, N>& a, double c) {
  return a * (1.0 / c);
}
template <class T, int N>
Jet<T, N> operator/(double c, const Jet<T, N>& a) {
  return Jet<T, N>(c) / a;
}
template <class T, int N>
Jet<T, N> sin(const Jet<T, N>& a) {
  using std::cos;
  using std::sin;
  Jet<T, N> r;
  r.v = sin(a.v);
  const T c = cos(a.v);
  for (int i = 0; i < N; ++i) r.d[i] = c * a.d[i];
  return r;
}
template <class T, int N>
Jet<T, N> cos(const Jet<T, N>& a) {
  using std::cos;
  using std::sin;
  Jet<T, N> r;
  r.v = cos(a.v);
  const T s = -sin(a.v);
  for (int i = 0; i < N; ++i) r.d[i] = s * a.d[i];
  return r;
}
template <class T, int N>
Jet<T, N> sqrt(const Jet<T, N>& a) {
  using std::sqrt;
  Jet<T, N> r;
  r.v = sqrt(a.v);
  const T h = 0.5 / r.v;
  for (int i = 0; i < N; ++i) r.d[i] = h * a.d[i];
  return r;
}

// ---------------------------------------------------------------------------------------------
/// One plane wave amp * sin(2 pi (k . x) - omega t + phase); integer k keeps the field
/// periodic on the unit square / cube.
struct Wave {
  double amp{0.0};
  int kx{0}, ky{0}, kz{0};
  double omega{0.0};
  double phase{0.0};
};

/// mean + sum of waves.
struct Field {
  double mean{0.0};
  std::vector<Wave> waves;

  template <class T>
  T Eval(const T& t, const T& x, const T& y, const T& z) const {
    using std::sin;
    T f(mean);
    for (const Wave& w : waves)
      f = f + w.amp * sin(2.0 * common::kPi * (w.kx * x + w.ky * y + w.kz * z) - w.omega * t + w.phase);
    return f;
  }
};

/// Manufactured flow: primitive fields rho, u, v, w, p of (t, x) and the gas.
struct ManufacturedSolution {
  Field rho, u, v, w, p;
  numerics::GasModel gas;
  bool viscous{true};

  /// Exact primitive state at (t, x).
  numerics::Primitive At(double t, const numerics::Vec3& x) const {
    return {rho.Eval(t, x[0], x[1], x[2]),
            numerics::Vec3(u.Eval(t, x[0], x[1], x[2]), v.Eval(t, x[0], x[1], x[2]),
                           w.Eval(t, x[0], x[1], x[2])),
            p.Eval(t, x[0], x[1], x[2])};
  }
  double Temperature(double t, const numerics::Vec3& x) const {
    const numerics::Primitive q = At(t, x);
    return q.p / (q.rho * gas.gas_constant);
  }

  /// Viscosity law written out independently of GasModel::Viscosity.
  template <class T>
  T Viscosity(const T& temp) const {
    using std::sqrt;
    if (!gas.sutherland) return T(gas.mu_ref);
    const double s = gas.sutherland_ratio;
    return gas.mu_ref * (1.0 + s) * temp * sqrt(temp) / (temp + s);
  }

  /// Conserved variables (row 0) and total fluxes F_c - F_v in x, y, z (rows 1-3) at (t, x)
  /// in scalar type T; first derivatives of the primitives by one inner Jet level.
  template <class T>
  std::array<std::array<T, 5>, 4> CalcFluxes(const T& t, const T& x, const T& y,
                                             const T& z) const {
    using J = Jet<T, 4>;  // partials d/dt, d/dx, d/dy, d/dz
    const J jt(t, 0), jx(x, 1), jy(y, 2), jz(z, 3);
    const J r = rho.Eval(jt, jx, jy, jz);
    const std::array<J, 3> vel{u.Eval(jt, jx, jy, jz), v.Eval(jt, jx, jy, jz),
                               w.Eval(jt, jx, jy, jz)};
    const J pr = p.Eval(jt, jx, jy, jz);
    const J temp = pr / (r * gas.gas_constant);
    const double g = gas.gamma;
    const T E = pr.v / (g - 1.0) + 0.5 * r.v * (vel[0].v * vel[0].v + vel[1].v * vel[1].v +
                                                 vel[2].v * vel[2].v);
    // Stress tensor (Stokes hypothesis) and heat flux (Fourier), grad index j = d[1 + j].
    std::array<std::array<T, 3>, 3> tau;
    std::array<T, 3> q;
    if (viscous) {
      const T mu = Viscosity(temp.v);
      const T k = mu * (g * gas.gas_constant / (g - 1.0)) / gas.prandtl;  // mu cp / Pr
      const T div = vel[0].d[1] + vel[1].d[2] + vel[2].d[3];
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
          tau[i][j] = mu * (vel[i].d[1 + j] + vel[j].d[1 + i]);
          if (i == j) tau[i][j] = tau[i][j] - (2.0 / 3.0) * mu * div;
        }
        q[i] = -(k * temp.d[1 + i]);
      }
    } else {
      for (auto& row : tau) row.fill(T(0.0));
      q.fill(T(0.0));
    }
    std::array<std::array<T, 5>, 4> out;
    out[0] = {r.v, r.v * vel[0].v, r.v * vel[1].v, r.v * vel[2].v, E};
    for (int j = 0; j < 3; ++j) {
      const T uj = vel[j].v;
      std::array<T, 5>& f = out[1 + j];
      f[0] = r.v * uj;
      for (int i = 0; i < 3; ++i) f[1 + i] = r.v * vel[i].v * uj - tau[i][j];
      f[1 + j] = f[1 + j] + pr.v;
      T work(0.0);  // u_i tau_ij
      for (int i = 0; i < 3; ++i) work = work + vel[i].v * tau[i][j];
      f[4] = (E + pr.v) * uj - work + q[j];
    }
    return out;
  }

  /// Source S = dW/dt + div(F_c - F_v) at (t, x), by one more (outer) Jet level.
  numerics::Vec5 CalcSource(double t, const numerics::Vec3& x) const {
    using D = Jet<double, 4>;
    const auto f = CalcFluxes(D(t, 0), D(x[0], 1), D(x[1], 2), D(x[2], 3));
    numerics::Vec5 s;
    for (int c = 0; c < 5; ++c)
      s[c] = f[0][static_cast<std::size_t>(c)].d[0] + f[1][static_cast<std::size_t>(c)].d[1] +
             f[2][static_cast<std::size_t>(c)].d[2] + f[3][static_cast<std::size_t>(c)].d[3];
    return s;
  }
};

}  // namespace hmb::test::mms
