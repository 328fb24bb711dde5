# app_cli: command-line handling shared by the programs (CLI11, libcli11-dev): validated
# numbers, the azimuth-step option, one exit-code map. Programs only; no library links it.
find_package(CLI11 REQUIRED)
add_library(app_cli STATIC cli.cc)
target_link_libraries(app_cli PUBLIC CLI11::CLI11 hfm PRIVATE skdi_warnings)
