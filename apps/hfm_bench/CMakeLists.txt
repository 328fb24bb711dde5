# hfm_bench: performance figures of the standalone flight model (prints figures; not a test).
add_executable(hfm_bench hfm_bench.cc)
target_link_libraries(hfm_bench PRIVATE app_cli hfm skdi_warnings)
# Default aircraft file: the Sea King in the source tree (overridable with --aircraft).
target_compile_definitions(hfm_bench PRIVATE SKDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
