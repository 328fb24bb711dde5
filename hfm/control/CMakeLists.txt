# hfm::control: CARE/LQR, gain scheduling, PI augmentation, blade-passage filter, inverse
# simulation, trajectories, ADS-33E-PRF checks (seed Section 3.2, 5.2).
target_sources(hfm PRIVATE
  care.cc
  lqr.cc
  inverse_simulation.cc
  pi_augmentation.cc
  trajectory.cc
  gain_schedule.cc
  ads33.cc
  autopilot.cc
  autopilot_weights.cc
  autopilot_flight.cc
  lqr_file.cc)
# lqr_file.cc writes JSON with nlohmann-json (header only; not part of hfm's interface).
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(hfm PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
