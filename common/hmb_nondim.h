// The HMB non-dimensionalisation (seed paper, Section 2.4 and Table 2) and the transforms
// between HFM's frames (E earth NED, B body) and the CFD's earth-fixed grid frame G.
// This header is the ONE place where these conversions live; libhfm, coupling_proto and the
// hmb solver all include it. Header-only, Eigen-only.
//
// HMB stores every quantity non-dimensionally with three reference values: a length L_ref,
// a velocity V_ref and a density rho_ref. Derived references:
//   time     t_ref = L_ref / V_ref                 angular rate  w_ref = V_ref / L_ref
//   force    F_ref = rho_ref V_ref^2 L_ref^2       moment        M_ref = F_ref L_ref
//   pressure p_ref = rho_ref V_ref^2
// A non-dimensional value (suffix _nd at boundaries) is the SI value divided by its reference.
//
// Table 2 of the seed paper: two variants of the reference values.
//
// | quantity (non-dim.)   | HMB wind-tunnel frame  | HMB earth-fixed frame | HFM (SI)             |
// |-----------------------|------------------------|-----------------------|----------------------|
// | tip speed V_tip       | 1/mu                   | 1                     | Omega R              |
// | rotational speed      | 1/(mu R)               | 1/R                   | V_tip / R            |
// | time step             | 2 pi mu R / N          | 2 pi R / N            | 2 pi R / (N V_tip)   |
// | reference length      | 1 rotor chord          | 1 m                   | 1 m                  |
// | azimuth step          | 2 pi / N               | 2 pi / N              | 2 pi / N             |
//
// (R in the non-dimensional columns is R / L_ref; N is the number of steps per revolution;
// mu = U_inf / (Omega R) the advance ratio.) Wind-tunnel frame: V_ref = U_inf (free stream),
// L_ref = chord. Earth-fixed frame: V_ref = Omega R (tip speed), L_ref = 1 m; the advance ratio
// then enters through the mesh velocity (Sec. 2.4).
//
// The grid frame G is earth-fixed (inertial); its pose in E is X_EG = (R_EG, p_EGo_E). Since G
// does not move relative to E, velocities relative to E and relative to G are the same vector,
// only expressed in other axes.
#pragma once

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/error.h"

namespace common {

/// Which column of seed Table 2 the reference values follow.
enum class HmbNondimFrame {
  kWindTunnel,  ///< V_ref = U_inf, L_ref = one rotor chord.
  kEarthFixed,  ///< V_ref = Omega R (tip speed), L_ref = 1 m.
};

inline const char* ToString(HmbNondimFrame f) {
  return f == HmbNondimFrame::kWindTunnel ? "wind-tunnel" : "earth-fixed";
}

/// Reference values of the HMB non-dimensionalisation plus the main-rotor data that Table 2
/// is expressed with. Plain aggregate; build it with MakeHmbEarthFixedReference() or
/// MakeHmbWindTunnelReference(), which validate.
struct HmbReference {
  HmbNondimFrame frame{HmbNondimFrame::kEarthFixed};
  double length{1.0};        ///< L_ref [m].
  double velocity{1.0};      ///< V_ref [m/s].
  double density{1.225};     ///< rho_ref [kg/m^3].
  double rotor_radius{1.0};  ///< Main-rotor radius R [m].
  double tip_speed{1.0};     ///< Main-rotor tip speed Omega R [m/s].

  // ---- derived reference values (SI) ----
  double time() const { return length / velocity; }                 ///< t_ref [s].
  double angular_rate() const { return velocity / length; }         ///< w_ref [rad/s].
  double force() const { return density * velocity * velocity * length * length; }  ///< [N].
  double moment() const { return force() * length; }               ///< M_ref [N m].
  double pressure() const { return density * velocity * velocity; }  ///< p_ref [Pa].
  double rotor_speed() const { return tip_speed / rotor_radius; }   ///< Omega [rad/s].

  // ---- SI -> non-dimensional (T is double or an Eigen vector) ----
  template <class T> T NondimLength(const T& x_m) const { return x_m / length; }
  template <class T> T NondimVelocity(const T& v_m_per_s) const { return v_m_per_s / velocity; }
  template <class T> T NondimTime(const T& t_s) const { return t_s / time(); }
  template <class T> T NondimAngularRate(const T& w_radps) const { return w_radps / angular_rate(); }
  template <class T> T NondimForce(const T& f_n) const { return f_n / force(); }
  template <class T> T NondimMoment(const T& m_nm) const { return m_nm / moment(); }
  template <class T> T NondimPressure(const T& p_pa) const { return p_pa / pressure(); }

  // ---- non-dimensional -> SI ----
  template <class T> T SiLength(const T& x_nd) const { return x_nd * length; }
  template <class T> T SiVelocity(const T& v_nd) const { return v_nd * velocity; }
  template <class T> T SiTime(const T& t_nd) const { return t_nd * time(); }
  template <class T> T SiAngularRate(const T& w_nd) const { return w_nd * angular_rate(); }
  template <class T> T SiForce(const T& f_nd) const { return f_nd * force(); }
  template <class T> T SiMoment(const T& m_nd) const { return m_nd * moment(); }
  template <class T> T SiPressure(const T& p_nd) const { return p_nd * pressure(); }

  /// Throws InputError naming the offending value unless every value is finite and > 0.
  void Validate() const {
    auto check = [](const char* name, double v, const char* unit) {
      if (!std::isfinite(v) || v <= 0.0)
        throw InputError(std::string("HmbReference: ") + name + " = " + std::to_string(v) +
                         " " + unit + " is invalid; expected a finite value > 0");
    };
    check("rotor_radius", rotor_radius, "m");
    check("tip_speed", tip_speed, "m/s");
    check("length", length, "m");
    check("velocity", velocity, "m/s");
    check("density", density, "kg/m^3");
    if (frame == HmbNondimFrame::kEarthFixed && velocity != tip_speed)
      throw InputError("HmbReference: earth-fixed frame needs velocity == tip_speed (V_tip = 1, "
                       "seed Table 2); got velocity " + std::to_string(velocity) +
                       " m/s, tip_speed " + std::to_string(tip_speed) +
                       " m/s. Use MakeHmbEarthFixedReference()");
  }
};

/// Earth-fixed column of Table 2: V_ref = tip speed, L_ref = 1 m.
/// @pre rotor_radius [m], rotor_speed Omega [rad/s] and density [kg/m^3] finite and > 0.
inline HmbReference MakeHmbEarthFixedReference(double rotor_radius, double rotor_speed,
                                               double density) {
  HmbReference r;
  r.frame = HmbNondimFrame::kEarthFixed;
  r.length = 1.0;
  r.rotor_radius = rotor_radius;
  r.tip_speed = rotor_speed * rotor_radius;
  r.velocity = r.tip_speed;
  r.density = density;
  r.Validate();
  return r;
}

/// Wind-tunnel column of Table 2: V_ref = free-stream speed U_inf, L_ref = one rotor chord.
/// @pre all arguments finite and > 0 (a hover has no wind-tunnel non-dimensionalisation).
inline HmbReference MakeHmbWindTunnelReference(double rotor_radius, double rotor_speed,
                                               double chord, double freestream_speed,
                                               double density) {
  HmbReference r;
  r.frame = HmbNondimFrame::kWindTunnel;
  r.length = chord;
  r.velocity = freestream_speed;
  r.rotor_radius = rotor_radius;
  r.tip_speed = rotor_speed * rotor_radius;
  r.density = density;
  r.Validate();
  return r;
}

// ---- Table 2, row by row (non-dimensional HMB values) ----

/// Advance ratio mu = V_ref / (Omega R) of the wind-tunnel frame; 1 in the earth-fixed one [-].
inline double CalcHmbAdvanceRatio(const HmbReference& r) { return r.velocity / r.tip_speed; }
/// Non-dimensional tip speed: 1/mu (wind tunnel), 1 (earth-fixed) [-].
inline double CalcHmbTipSpeed(const HmbReference& r) { return r.tip_speed / r.velocity; }
/// Non-dimensional rotational speed: 1/(mu R) (wind tunnel), 1/R (earth-fixed) [-].
inline double CalcHmbRotationalSpeed(const HmbReference& r) {
  return r.NondimAngularRate(r.rotor_speed());
}
/// Non-dimensional time step for N steps per main-rotor revolution:
/// 2 pi mu R / N (wind tunnel), 2 pi R / N (earth-fixed) [-].
inline double CalcHmbTimeStep(const HmbReference& r, double steps_per_revolution) {
  return 2.0 * std::numbers::pi * CalcHmbAdvanceRatio(r) * r.NondimLength(r.rotor_radius) /
         steps_per_revolution;
}
/// HFM (SI) time step 2 pi R / (N V_tip) [s].
inline double CalcHfmTimeStep(double rotor_radius, double tip_speed,
                              double steps_per_revolution) {
  return 2.0 * std::numbers::pi * rotor_radius / (steps_per_revolution * tip_speed);
}
/// Main-rotor azimuth step omega dt = 2 pi / N, the same in every column [rad].
inline double CalcAzimuthStep(double steps_per_revolution) {
  return 2.0 * std::numbers::pi / steps_per_revolution;
}

// ---- frames: E (earth NED), B (body), G (CFD earth-fixed grid) ----

/// Pose X_EG of the earth-fixed CFD grid frame G in E.
struct HmbGridFrame {
  Eigen::Matrix3d R_EG{Eigen::Matrix3d::Identity()};  ///< takes G components to E [-].
  Eigen::Vector3d p_EGo_E{Eigen::Vector3d::Zero()};   ///< G's origin in E [m].

  Eigen::Matrix3d R_GE() const { return R_EG.transpose(); }
  /// Position of a point given in E [m] -> in G [m].
  Eigen::Vector3d PointEToG(const Eigen::Vector3d& p_E) const { return R_GE() * (p_E - p_EGo_E); }
  /// Position of a point given in G [m] -> in E [m].
  Eigen::Vector3d PointGToE(const Eigen::Vector3d& p_G) const { return R_EG * p_G + p_EGo_E; }
  /// A free vector (force, moment, velocity, rate) from E axes to G axes.
  Eigen::Vector3d VectorEToG(const Eigen::Vector3d& v_E) const { return R_GE() * v_E; }
  Eigen::Vector3d VectorGToE(const Eigen::Vector3d& v_G) const { return R_EG * v_G; }
  /// A free vector from B axes to G axes, given the attitude R_EB.
  Eigen::Vector3d VectorBToG(const Eigen::Matrix3d& R_EB, const Eigen::Vector3d& v_B) const {
    return R_GE() * (R_EB * v_B);
  }
  Eigen::Vector3d VectorGToB(const Eigen::Matrix3d& R_EB, const Eigen::Vector3d& v_G) const {
    return R_EB.transpose() * (R_EG * v_G);
  }
  /// A point given in B relative to the CG -> in G, given the CG position p_EB_E and R_EB.
  Eigen::Vector3d PointBToG(const Eigen::Vector3d& p_EB_E, const Eigen::Matrix3d& R_EB,
                            const Eigen::Vector3d& p_B) const {
    return PointEToG(p_EB_E + R_EB * p_B);
  }
  Eigen::Vector3d PointGToB(const Eigen::Vector3d& p_EB_E, const Eigen::Matrix3d& R_EB,
                            const Eigen::Vector3d& p_G) const {
    return R_EB.transpose() * (PointGToE(p_G) - p_EB_E);
  }

  /// Throws InputError unless R_EG is a proper rotation (to 1e-12) and p_EGo_E finite.
  void Validate() const {
    const double orth = (R_EG * R_EG.transpose() - Eigen::Matrix3d::Identity()).norm();
    if (!R_EG.allFinite() || !(orth < 1e-12) || !(std::abs(R_EG.determinant() - 1.0) < 1e-12))
      throw InputError("HmbGridFrame: R_EG is not a proper rotation (|R R^T - I| = " +
                       std::to_string(orth) + ", det = " + std::to_string(R_EG.determinant()) +
                       "); give an orthonormal right-handed matrix");
    if (!p_EGo_E.allFinite())
      throw InputError("HmbGridFrame: p_EGo_E has a non-finite entry");
  }
};

/// The conventional CFD axes: x north, y west, z up, origin at E's origin (R_EG = Rx(pi)).
inline HmbGridFrame MakeHmbGridFrameZUp(const Eigen::Vector3d& p_EGo_E = Eigen::Vector3d::Zero()) {
  HmbGridFrame g;
  g.R_EG << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  g.p_EGo_E = p_EGo_E;
  return g;
}

/// Moment about point q from the moment about point p of a force system with resultant F
/// (all in one frame, one unit system): M_q = M_p + (p - q) x F.
inline Eigen::Vector3d ShiftMoment(const Eigen::Vector3d& M_p, const Eigen::Vector3d& F,
                                   const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  return M_p + (p - q).cross(F);
}

}  // namespace common
