// The aircraft definition: typed, validated, SI inside. Read once from an aircraft file
// (format: common/config_file.h) by LoadAircraftConfig; units are in the key names there and
// converted here, once. Unknown, missing and out-of-range keys are errors naming the file,
// the line, the key, the value and the expected range.
//
// File layout (see examples/aircraft/sea_king_mk50.toml for a complete, commented example):
//   [aircraft]        name, mass_kg, I_xx_kg_m2 .. I_zz_kg_m2, I_xy_kg_m2, I_xz_kg_m2, I_yz_kg_m2
//   [rotor.main]      rotor keys (below)
//   [rotor.tail]      rotor keys
//   [fuselage]        reference_point_B_m, drag_area_x_m2, drag_area_y_m2, drag_area_z_m2,
//                     munk_volume_pitch_m3, munk_volume_yaw_m3
//   [surface.<name>]  aerodynamic_centre_B_m, chord_axis_B, normal_B, area_m2,
//                     lift_curve_slope_per_rad, zero_lift_drag, aspect_ratio,
//                     oswald_efficiency, incidence_deg     (any number of surfaces)
// Rotor keys: num_blades, num_elements, radius_m, root_cutout_r_over_R, chord_m, twist_deg,
//   hinge_offset_m, blade_mass_kg, flap_spring_n_m_per_rad, pitch_flap_coupling,
//   rotor_speed_rad_per_s, spin (ccw_about_thrust_axis | cw_about_thrust_axis),
//   tip_loss_factor, hub_position_B_m, thrust_axis_B, azimuth_zero_axis_B, aerofoil_file
//   (C81, relative to the aircraft file), inflow_apparent_mass (peters_he | pitt_peters).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hfm/aero/aerofoil_table.h"
#include "hfm/airframe/fuselage.h"
#include "hfm/airframe/lifting_surface.h"
#include "hfm/dynamics/rigid_body.h"
#include "hfm/rotor/blade_element_rotor.h"

namespace hfm::vehicle {

struct AircraftConfig {
  std::string name;
  std::string source_path;  ///< File it was read from (empty if built in code).
  dynamics::MassProperties mass;
  rotor::RotorConfig main_rotor;
  rotor::RotorConfig tail_rotor;
  std::shared_ptr<const aero::AerofoilTable> main_aerofoil;
  std::shared_ptr<const aero::AerofoilTable> tail_aerofoil;
  airframe::FuselageConfig fuselage;
  std::vector<airframe::LiftingSurfaceConfig> surfaces;
  /// FNV-1a 64-bit hash of the aircraft file and the aerofoil files it names, byte for byte
  /// (so two processes can check that they fly the same aircraft).
  std::uint64_t definition_hash{};
};

/// Reads and validates an aircraft file. Throws common::InputError.
AircraftConfig LoadAircraftConfig(const std::string& path);

/// FNV-1a 64-bit hash of a byte string, continuing from `seed`.
std::uint64_t HashBytes(const std::string& bytes, std::uint64_t seed = 14695981039346656037ull);

}  // namespace hfm::vehicle
