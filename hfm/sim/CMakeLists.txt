# hfm::sim: time integration and simulation runs.
target_sources(hfm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/azimuth_step.cc ${CMAKE_CURRENT_SOURCE_DIR}/integrator.cc ${CMAKE_CURRENT_SOURCE_DIR}/simulation.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/residual_cancellation.cc)
