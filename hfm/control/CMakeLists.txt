# hfm::control: CARE/LQR, gain scheduling, PI augmentation, blade-passage filter, inverse
# simulation, trajectories, ADS-33E-PRF checks, the LQR result file (seed Section 3.2, 5.2).
target_sources(hfm PRIVATE
  care.cc
  lqr.cc
  lqr_file.cc
  inverse_simulation.cc
  pi_augmentation.cc
  trajectory.cc
  gain_schedule.cc
  ads33.cc
  autopilot.cc
  autopilot_weights.cc
  autopilot_flight.cc)
