# coupling_bench: round-trip latency of the bridge, raw ZeroMQ against the full session
# (prints figures; not a test).
if(TARGET coupling)
  add_executable(coupling_bench coupling_bench.cc)
  target_link_libraries(coupling_bench PRIVATE coupling app_cli skdi_warnings)
endif()
