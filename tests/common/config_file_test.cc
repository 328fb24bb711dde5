#include "common/config_file.h"

#include <unistd.h>

#include <catch2/catch.hpp>

#include "support/error_of.h"

#include <filesystem>
#include <fstream>

using common::InputError;
using common::ConfigDocument;
using common::Range;
using Catch::Matchers::Contains;

namespace {

// Message of the common::InputError thrown by f (fails the test if nothing is thrown).
using hfm::testing::ErrorOf;

constexpr const char* kAircraft = R"(# Sea King (test subset)
[rotor.main]            # main rotor
radius_m = 9.4488
num_blades = 5
p_BH_B_m = [0.31, 0.0, -2.58]   # hub position
name = "main rotor"
aerofoil = data/naca0012.csv
teetering = false
inflow = peters_he

[gains]
K = [[1, 2, 3],
     [4, 5, 6]]   # 2x3
empty = []

[surface.fin]
area_m2 = 1.2
[surface.tailplane]
area_m2 = 2.0
)";

}  // namespace

TEST_CASE("config: typed getters read every kind of value", "[config]") {
  const auto doc = ConfigDocument::ParseString(kAircraft, "cases/sea_king.cfg");
  const auto& rotor = doc.Section("rotor.main");
  CHECK(rotor.GetDouble("radius_m", Range::OpenClosed(0, 50)) == 9.4488);
  CHECK(rotor.GetInt("num_blades", 1, 8) == 5);
  const Eigen::Vector3d p = rotor.GetVector3("p_BH_B_m");
  CHECK(p == Eigen::Vector3d(0.31, 0.0, -2.58));
  CHECK(rotor.GetString("name") == "main rotor");
  CHECK(rotor.GetPath("aerofoil") == "cases/data/naca0012.csv");
  CHECK_FALSE(rotor.GetBool("teetering"));
  CHECK(rotor.GetEnum("inflow", {"uniform", "peters_he"}) == "peters_he");
  CHECK_FALSE(rotor.GetOptionalDouble("twist_deg").has_value());

  const auto& gains = doc.Section("gains");
  const Eigen::MatrixXd K = gains.GetMatrix("K", 2, 3);
  CHECK(K(0, 0) == 1.0);
  CHECK(K(1, 2) == 6.0);
  CHECK(gains.GetMatrix("empty").rows() == 0);

  CHECK(doc.SectionNames() == std::vector<std::string>{"rotor.main", "gains", "surface.fin",
                                                       "surface.tailplane"});
  const auto surfaces = doc.SectionNames("surface.");
  REQUIRE(surfaces.size() == 2);
  for (const auto& s : surfaces) CHECK(doc.Section(s).GetDouble("area_m2", Range::Positive()) > 0);
  CHECK(doc.ResolvePath("x.csv") == "cases/x.csv");
  CHECK(doc.ResolvePath("/abs/x.csv") == "/abs/x.csv");
  CHECK_NOTHROW(doc.CheckAllConsumed());
}

TEST_CASE("config: out-of-range and wrong-type values name file, line, key, value, range",
          "[config]") {
  const auto doc = ConfigDocument::ParseString(
      "[rotor.main]\nradius_m = -3\nnum_blades = 2.5\nflag = yes\nmode = peter_he\n"
      "p_m = [1, 2]\nq_m = [1, x, 3]\nK = [[1, 2], [3]]\ntext = [1]\n",
      "sea_king.cfg");
  const auto& s = doc.Section("rotor.main");
  CHECK(ErrorOf([&] { s.GetDouble("radius_m", Range::OpenClosed(0, 50)); }) ==
        "sea_king.cfg:2: [rotor.main] radius_m = -3: expected a number in (0, 50]");
  CHECK(ErrorOf([&] { s.GetInt("num_blades", 1, 8); }) ==
        "sea_king.cfg:3: [rotor.main] num_blades = 2.5: expected an integer in [1, 8]");
  CHECK(ErrorOf([&] { s.GetBool("flag"); }) ==
        "sea_king.cfg:4: [rotor.main] flag = yes: expected true or false");
  CHECK(ErrorOf([&] { s.GetEnum("mode", {"uniform", "peters_he"}); }) ==
        "sea_king.cfg:5: [rotor.main] mode = peter_he: expected one of 'uniform' or "
        "'peters_he'; did you mean 'peters_he'?");
  CHECK(ErrorOf([&] { s.GetVector3("p_m"); }) ==
        "sea_king.cfg:6: [rotor.main] p_m = [1, 2]: expected a list of 3 numbers, got 2");
  CHECK_THAT(ErrorOf([&] { s.GetVector3("q_m"); }),
             Contains("sea_king.cfg:7: [rotor.main] q_m = [1, x, 3]") &&
                 Contains("entry 2 is x"));
  CHECK_THAT(ErrorOf([&] { s.GetMatrix("K", -1, 2); }),
             Contains("sea_king.cfg:8:") && Contains("row 2 has 1 entries, expected 2"));
  CHECK_THAT(ErrorOf([&] { s.GetString("text"); }),
             Contains("sea_king.cfg:9: [rotor.main] text = [1]: expected a string"));
  CHECK_THAT(ErrorOf([&] { s.GetDouble("radius_m", Range::Positive()); }),
             Contains("expected a number in (0, inf)"));
  CHECK_THAT(ErrorOf([&] { s.GetDouble("flag"); }),
             Contains("flag = yes: expected a number"));
}

TEST_CASE("config: missing keys and sections suggest the closest name", "[config]") {
  const auto doc =
      ConfigDocument::ParseString("[rotor.main]\nradus_m = 8\n[rotor.tial]\nx = 1\n", "a.cfg");
  const auto& s = doc.Section("rotor.main");
  CHECK(ErrorOf([&] { s.GetDouble("radius_m"); }) ==
        "a.cfg:1: [rotor.main] missing key 'radius_m': expected a number; did you mean "
        "'radus_m' on line 2?");
  CHECK(ErrorOf([&] { s.GetDouble("chord_m"); }) ==
        "a.cfg:1: [rotor.main] missing key 'chord_m': expected a number; add a line "
        "'chord_m = ...' to the section");
  CHECK(ErrorOf([&] { doc.Section("rotor.tail"); }) ==
        "a.cfg: missing section [rotor.tail]; did you mean [rotor.tial] on line 3?");
  CHECK_THAT(ErrorOf([&] { doc.Section("fuselage"); }),
             Contains("a.cfg: missing section [fuselage]"));
}

TEST_CASE("config: CheckAllConsumed reports unknown keys and sections with suggestions",
          "[config]") {
  const auto doc = ConfigDocument::ParseString(
      "[rotor.main]\nradius_m = 8\ntwsit_deg = -8\nfoo = 1\n[rotr.tail]\nradius_m = 1\n",
      "b.cfg");
  const auto& s = doc.Section("rotor.main");
  s.GetDouble("radius_m");
  CHECK_FALSE(s.GetOptionalDouble("twist_deg"));
  CHECK_FALSE(doc.HasSection("rotor.tail"));
  const std::string message = ErrorOf([&] { doc.CheckAllConsumed(); });
  CHECK_THAT(message, Contains("b.cfg:3: [rotor.main] unknown key 'twsit_deg'; did you mean "
                               "'twist_deg'?"));
  CHECK_THAT(message, Contains("b.cfg:4: [rotor.main] unknown key 'foo'; known keys: "
                               "radius_m, twist_deg"));
  CHECK_THAT(message, Contains("b.cfg:5: unknown section [rotr.tail]; did you mean "
                               "[rotor.tail]?"));
}

TEST_CASE("config: syntax errors give file:line and how to fix them", "[config]") {
  auto parse = [](const std::string& text) {
    return ErrorOf([&] { ConfigDocument::ParseString(text, "c.cfg"); });
  };
  CHECK(parse("[s]\nx = 1\n\nx = 2\n") ==
        "c.cfg:4: [s] duplicate key 'x' (first set on line 2); remove one of them");
  CHECK(parse("[s]\n[t]\n[s]\n") ==
        "c.cfg:3: duplicate section [s] (first on line 1); merge the two into one");
  CHECK(parse("[s]\nradius_m 9.4\n") ==
        "c.cfg:2: [s] missing '=' after key 'radius_m'; write 'radius_m = value'");
  CHECK(parse("[s]\nname = \"abc\n") ==
        "c.cfg:2: [s] name: unterminated string; add the closing '\"' on the same line");
  CHECK(parse("[s]\nv = [1, 2,\n 3\n\nw = 1\n") ==
        "c.cfg:5: [s] v: expected ',' or ']' in the list opened on line 2, got 'w = 1'");
  CHECK(parse("[s]\nv = [1, 2,\n 3\n") ==
        "c.cfg:2: [s] v: unterminated list (opened on line 2); add the closing ']'");
  CHECK_THAT(parse("[s]\nradius_m = 9.4 m\n"),
             Contains("c.cfg:2: [s] radius_m = 9.4: unexpected text 'm' after the value"));
  CHECK(parse("[s]\nx = nan\n") ==
        "c.cfg:2: [s] x: non-finite number 'nan' is not allowed; expected a finite number");
  CHECK_THAT(parse("[s]\nx = -inf\n"), Contains("c.cfg:2:") && Contains("non-finite"));
  CHECK_THAT(parse("[s]\nx = 1e400\n"), Contains("c.cfg:2:") && Contains("'1e400'"));
  CHECK_THAT(parse("[s]\nx = 1.2.3\n"), Contains("not a valid finite number"));
  CHECK(parse("x = 1\n") ==
        "c.cfg:1: key 'x' is outside any section; add a [section] header above it");
  CHECK_THAT(parse("[rotor main]\n"), Contains("c.cfg:1: invalid section name [rotor main]"));
  CHECK_THAT(parse("[s\n"), Contains("c.cfg:1: unterminated section header '[s'"));
  CHECK_THAT(parse("[s] x = 1\n"), Contains("c.cfg:1: unexpected text 'x = 1' after section"));
  CHECK_THAT(parse("[s]\nx =\n"), Contains("c.cfg:2: [s] x = : missing value after '='"));
  CHECK_THAT(parse("[s]\nx = # c\n"), Contains("c.cfg:2: [s] x = : missing value"));
  CHECK_THAT(parse("[s]\n2x = 1\n"), Contains("c.cfg:2: [s] invalid key '2x'"));
  CHECK_THAT(parse("[s]\n= 1\n"), Contains("c.cfg:2: [s] missing key before '='"));
  CHECK_THAT(parse("[s]\nx = [1,, 2]\n"), Contains("c.cfg:2: [s] x: expected a list entry"));
  CHECK_THAT(parse("[s]\nx = \"a\\q\"\n"), Contains("unknown escape '\\q'"));
}

TEST_CASE("config: comments, CRLF, strings with '#', signs and exponents", "[config]") {
  const auto doc = ConfigDocument::ParseString(
      "# header\r\n[s]\r\nname = \"a # b \\\"q\\\"\" # comment\r\nx = +1.5e-3\r\n"
      "y = -.5\r\nlist = [\"a\", b, 3]\r\ncompact=[[1,2]]#c\r\n",
      "d.cfg");
  const auto& s = doc.Section("s");
  CHECK(s.GetString("name") == "a # b \"q\"");
  CHECK(s.GetDouble("x") == 1.5e-3);
  CHECK(s.GetDouble("y") == -0.5);
  CHECK(s.GetStringList("list") == std::vector<std::string>{"a", "b", "3"});
  CHECK(s.Keys() == std::vector<std::string>{"name", "x", "y", "list", "compact"});
  CHECK(s.GetMatrix("compact", 1, 2)(0, 1) == 2.0);
  CHECK(s.MakeError("x", "must be less than y").what() ==
        std::string("d.cfg:4: [s] x = +1.5e-3: must be less than y"));
  doc.CheckAllConsumed();
}

TEST_CASE("config: ParseFile reads a file and reports unreadable paths", "[config]") {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("hfm_io_config_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = (dir / "a.cfg").string();
  {
    std::ofstream out(path);
    out << "[s]\nx_m = 2\n";
  }
  const auto doc = ConfigDocument::ParseFile(path);
  CHECK(doc.path() == path);
  CHECK(doc.Section("s").GetDouble("x_m") == 2.0);
  CHECK(doc.ResolvePath("b.csv") == (dir / "b.csv").string());
  CHECK_THAT(ErrorOf([&] { ConfigDocument::ParseFile((dir / "missing.cfg").string()); }),
             Contains("missing.cfg': No such file or directory"));
  std::filesystem::remove_all(dir);
}
