// hfm::sim::TimeHistory: columns by name, offsets from the start, and misuse named.
#include "hfm/sim/time_history.h"

#include <catch2/catch.hpp>

using Catch::Matchers::Contains;

TEST_CASE("time history: columns by name, scaled and as offsets from the start", "[history]") {
  hfm::sim::TimeHistory h;
  h.names = {"time_s", "z_e_m"};
  h.AddRow({0.0, -10.0});
  h.AddRow({0.5, -12.0});
  h.AddRow({1.0, -15.0});
  CHECK(h.Column("time_s") == std::vector<double>{0.0, 0.5, 1.0});
  CHECK(h.Column("z_e_m", -1.0) == std::vector<double>{10.0, 12.0, 15.0});
  CHECK(h.OffsetFromStart("z_e_m", -1.0) == std::vector<double>{0.0, 2.0, 5.0});
}

TEST_CASE("time history: a missing column and a short row are named", "[history]") {
  hfm::sim::TimeHistory h;
  h.names = {"time_s", "z_e_m"};
  CHECK_THROWS_WITH(h.AddRow({1.0}), "TimeHistory::AddRow: expected 2 values, got 1");
  CHECK_THROWS_WITH(h.Column("z_e"), Contains("no column 'z_e'; did you mean 'z_e_m'?"));
}
