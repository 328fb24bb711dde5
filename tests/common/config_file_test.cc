// The project's validation rules on top of toml++: typed getters, ranges, integers vs numbers,
// enums, unknown keys and sections with "did you mean", missing keys, wrong types, nan/inf,
// duplicates, line numbers, path resolution, matrix shapes, and numbers written so that they
// read back exactly.
#include "common/config_file.h"

#include <unistd.h>

#include <catch2/catch.hpp>

#include "support/error_of.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

using common::ConfigDocument;
using common::ConfigValue;
using common::InputError;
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
aerofoil = "data/naca0012.csv"
teetering = false
inflow = "peters_he"

[gains]
K = [[1, 2, 3],
     [4, 5, 6]]   # 2x3
empty = []

[surface.fin]
area_m2 = 1.2
[surface.tailplane]
area_m2 = 2.0
)";

std::string ParseErrorOf(const std::string& text) {
  return ErrorOf([&] { ConfigDocument::ParseString(text, "c.toml"); });
}

}  // namespace

TEST_CASE("config: typed getters read every kind of value", "[config]") {
  const auto doc = ConfigDocument::ParseString(kAircraft, "cases/sea_king.toml");
  const auto& rotor = doc.Section("rotor.main");
  CHECK(rotor.line() == 2);
  CHECK(rotor.GetDouble("radius_m", Range::OpenClosed(0, 50)) == 9.4488);
  CHECK(rotor.GetInt("num_blades", 1, 8) == 5);
  CHECK(rotor.GetDouble("num_blades") == 5.0);  // a TOML integer is a number too
  const Eigen::Vector3d p = rotor.GetVector3("p_BH_B_m");
  CHECK(p == Eigen::Vector3d(0.31, 0.0, -2.58));
  CHECK(rotor.GetString("name") == "main rotor");
  CHECK(rotor.GetPath("aerofoil") == "cases/data/naca0012.csv");
  CHECK_FALSE(rotor.GetBool("teetering"));
  CHECK(rotor.GetEnum("inflow", {"uniform", "peters_he"}) == "peters_he");
  CHECK_FALSE(rotor.GetOptionalDouble("twist_deg").has_value());
  CHECK(rotor.Keys() == std::vector<std::string>{"radius_m", "num_blades", "p_BH_B_m", "name",
                                                 "aerofoil", "teetering", "inflow"});

  const auto& gains = doc.Section("gains");
  const Eigen::MatrixXd K = gains.GetMatrix("K", 2, 3);
  CHECK(K(0, 0) == 1.0);
  CHECK(K(0, 2) == 3.0);
  CHECK(K(1, 2) == 6.0);
  CHECK(gains.GetMatrix("empty").rows() == 0);

  // File order, not toml++'s (alphabetical) order; the parent tables "rotor" and "surface"
  // hold only sub-tables and are not sections of their own.
  CHECK(doc.SectionNames() == std::vector<std::string>{"rotor.main", "gains", "surface.fin",
                                                       "surface.tailplane"});
  const auto surfaces = doc.SectionNames("surface.");
  REQUIRE(surfaces.size() == 2);
  CHECK(doc.Section(surfaces[0]).GetDouble("area_m2", Range::Positive()) == 1.2);
  CHECK(doc.Section(surfaces[1]).GetDouble("area_m2", Range::Positive()) == 2.0);
  CHECK(doc.ResolvePath("x.csv") == "cases/x.csv");
  CHECK(doc.ResolvePath("/abs/x.csv") == "/abs/x.csv");
  CHECK_NOTHROW(doc.CheckAllConsumed());  // "rotor" and "surface" are not unread sections
}

TEST_CASE("config: out-of-range and wrong-type values name file, line, key, value, range",
          "[config]") {
  const auto doc = ConfigDocument::ParseString(
      "[rotor.main]\nradius_m = -3\nnum_blades = 2.5\nflag = \"yes\"\nmode = \"peter_he\"\n"
      "p_m = [1, 2]\nq_m = [1, \"x\", 3]\nK = [[1, 2], [3]]\ntext = [1]\nblades = 5.0\n"
      "big = 3000000000\nspin = 1\nL = [[1, 2], [true, 4]]\nrow = [1, 2]\npath = \"\"\n"
      "names = [\"a\", 2]\nwhen = 2024-01-01\n",
      "sea_king.toml");
  const auto& s = doc.Section("rotor.main");
  CHECK(ErrorOf([&] { s.GetDouble("radius_m", Range::OpenClosed(0, 50)); }) ==
        "sea_king.toml:2: [rotor.main] radius_m = -3: expected a number in (0, 50]");
  CHECK(ErrorOf([&] { s.GetInt("num_blades", 1, 8); }) ==
        "sea_king.toml:3: [rotor.main] num_blades = 2.5: expected an integer in [1, 8] (got a "
        "float)");
  // 5.0 is a TOML float, not an integer; the message shows it as written.
  CHECK(ErrorOf([&] { s.GetInt("blades", 1, 8); }) ==
        "sea_king.toml:10: [rotor.main] blades = 5.0: expected an integer in [1, 8] (got a "
        "float)");
  CHECK(ErrorOf([&] { s.GetInt("big", 0, 2000000000); }) ==
        "sea_king.toml:11: [rotor.main] big = 3000000000: expected an integer in [0, "
        "2000000000]");
  CHECK(ErrorOf([&] { s.GetBool("flag"); }) ==
        "sea_king.toml:4: [rotor.main] flag = \"yes\": expected true or false (got a string)");
  CHECK(ErrorOf([&] { s.GetEnum("mode", {"uniform", "peters_he"}); }) ==
        "sea_king.toml:5: [rotor.main] mode = \"peter_he\": expected one of 'uniform' or "
        "'peters_he'; did you mean 'peters_he'?");
  CHECK(ErrorOf([&] { s.GetEnum("spin", {"cw", "ccw"}); }) ==
        "sea_king.toml:12: [rotor.main] spin = 1: expected one of 'cw' or 'ccw' (got an "
        "integer)");
  CHECK(ErrorOf([&] { s.GetVector3("p_m"); }) ==
        "sea_king.toml:6: [rotor.main] p_m = [1, 2]: expected a list of 3 numbers, got 2");
  CHECK(ErrorOf([&] { s.GetVector3("q_m"); }) ==
        "sea_king.toml:7: [rotor.main] q_m = [1, \"x\", 3]: expected a list of 3 numbers; "
        "entry 2 is \"x\" (got a string)");
  CHECK(s.GetDoubleList("row", std::nullopt, Range::Positive()) == std::vector<double>{1, 2});
  CHECK(ErrorOf([&] { s.GetDoubleList("row", std::nullopt, Range::Closed(2, 3)); }) ==
        "sea_king.toml:14: [rotor.main] row = [1, 2]: expected a list of numbers in [2, 3]; "
        "entry 1 is 1");
  CHECK(ErrorOf([&] { s.GetMatrix("K", -1, 2); }) ==
        "sea_king.toml:8: [rotor.main] K = [[1, 2], [3]]: expected a matrix of 2 columns written "
        "as a list of rows, e.g. [[1, 2], [3, 4]]; row 2 has 1 entries, expected 2");
  CHECK_THAT(ErrorOf([&] { s.GetMatrix("K", 3, 2); }), Contains("; got 2 rows"));
  CHECK_THAT(ErrorOf([&] { s.GetMatrix("row"); }), Contains("; row 1 is not a list"));
  CHECK_THAT(ErrorOf([&] { s.GetMatrix("L", 2, 2); }),
             Contains("sea_king.toml:13: [rotor.main] L = [[1, 2], [true, 4]]: expected a 2x2 "
                      "matrix") &&
                 Contains("row 2 entry 1 is true (got a boolean)"));
  CHECK(ErrorOf([&] { s.GetString("text"); }) ==
        "sea_king.toml:9: [rotor.main] text = [1]: expected a string (got a list)");
  CHECK(ErrorOf([&] { s.GetStringList("names"); }) ==
        "sea_king.toml:16: [rotor.main] names = [\"a\", 2]: expected a list of strings; entry 2 "
        "is 2 (got an integer)");
  CHECK(ErrorOf([&] { s.GetStringList("names", 3); }) ==
        "sea_king.toml:16: [rotor.main] names = [\"a\", 2]: expected a list of 3 strings, got 2");
  CHECK(ErrorOf([&] { s.GetPath("path"); }) ==
        "sea_king.toml:15: [rotor.main] path = \"\": expected a file path");
  CHECK(ErrorOf([&] { s.GetDouble("when"); }) ==
        "sea_king.toml:17: [rotor.main] when = 2024-01-01: expected a number (got a date-time)");
  CHECK_THAT(ErrorOf([&] { s.GetDouble("radius_m", Range::Positive()); }),
             Contains("expected a number in (0, inf)"));
  CHECK(ErrorOf([&] { s.GetDouble("flag"); }) ==
        "sea_king.toml:4: [rotor.main] flag = \"yes\": expected a number (got a string)");
  CHECK(ErrorOf([&] { s.GetPath("flag_missing"); }) ==
        "sea_king.toml:1: [rotor.main] missing key 'flag_missing': expected a file path; add a "
        "line 'flag_missing = ...' to the section");
}

TEST_CASE("config: missing keys and sections suggest the closest name", "[config]") {
  const auto doc = ConfigDocument::ParseString(
      "[rotor.main]\nradus_m = 8\n[rotor.tial]\nx = 1\n[other]\n", "a.toml");
  const auto& s = doc.Section("rotor.main");
  CHECK(ErrorOf([&] { s.GetDouble("radius_m"); }) ==
        "a.toml:1: [rotor.main] missing key 'radius_m': expected a number; did you mean "
        "'radus_m' on line 2?");
  CHECK(ErrorOf([&] { s.GetDouble("chord_m"); }) ==
        "a.toml:1: [rotor.main] missing key 'chord_m': expected a number; add a line "
        "'chord_m = ...' to the section");
  CHECK(ErrorOf([&] { doc.Section("rotor.tail"); }) ==
        "a.toml: missing section [rotor.tail]; did you mean [rotor.tial] on line 3?");
  CHECK(ErrorOf([&] { doc.Section("fuselage"); }) ==
        "a.toml: missing section [fuselage]; add a line '[fuselage]' followed by its keys");
  // An empty table is a section; the parent "rotor" is a table, though not a listed section.
  CHECK(doc.HasSection("other"));
  CHECK(doc.Section("other").Keys().empty());
  CHECK(doc.HasSection("rotor"));
  CHECK(doc.SectionNames() == std::vector<std::string>{"rotor.main", "rotor.tial", "other"});
}

TEST_CASE("config: CheckAllConsumed reports unknown keys and sections with suggestions",
          "[config]") {
  const auto doc = ConfigDocument::ParseString(
      "[rotor.main]\nradius_m = 8\ntwsit_deg = -8\nfoo = 1\n[rotr.tail]\nradius_m = 1\n"
      "[wall.lid]\nvelocity_nd = [1, 0, 0]\n[wall.lid.extra]\nx = 1\n",
      "b.toml");
  const auto& s = doc.Section("rotor.main");
  s.GetDouble("radius_m");
  CHECK_FALSE(s.GetOptionalDouble("twist_deg"));
  CHECK_FALSE(doc.HasSection("rotor.tail"));
  for (const auto& name : doc.SectionNames("wall.")) {
    if (name == "wall.lid") doc.Section(name).GetVector3("velocity_nd");
  }
  const std::string message = ErrorOf([&] { doc.CheckAllConsumed(); });
  CHECK(message ==
        "b.toml:3: [rotor.main] unknown key 'twsit_deg'; did you mean 'twist_deg'?\n"
        "b.toml:4: [rotor.main] unknown key 'foo'; known keys: radius_m, twist_deg\n"
        "b.toml:5: unknown section [rotr.tail]; did you mean [rotor.tail]?\n"
        "b.toml:9: unknown section [wall.lid.extra]; this program does not use it: remove it "
        "or check its name");
}

TEST_CASE("config: TOML syntax errors give file:line:col and toml++'s description",
          "[config]") {
  CHECK_THAT(ParseErrorOf("[s]\nradius_m 9.4\n"),
             Contains("c.toml:2:10: ") && Contains("expected '='"));
  CHECK_THAT(ParseErrorOf("[s]\nv = [1, 2,\n 3\n\nw = 1\n"),
             Contains("c.toml:5:1: ") && Contains("array"));
  CHECK_THAT(ParseErrorOf("[s]\nradius_m = 9.4 m\n"), Contains("c.toml:2:"));
  CHECK_THAT(ParseErrorOf("[s]\nname = \"abc\n"), Contains("c.toml:2:"));
  CHECK_THAT(ParseErrorOf("[s]\nx = 1e400\n"), Contains("c.toml:2:") && Contains("1e400"));
  CHECK_THAT(ParseErrorOf("[s]\nx = 1.2.3\n"), Contains("c.toml:2:"));
  CHECK_THAT(ParseErrorOf("[s]\nx = .5\n"), Contains("c.toml:2:"));
  CHECK_THAT(ParseErrorOf("[s]\nx =\n"), Contains("c.toml:2:"));
  CHECK_THAT(ParseErrorOf("[s\n"), Contains("c.toml:1:"));
  // Words of the former format must now be quoted; the message says so.
  CHECK_THAT(ParseErrorOf("[s]\n\ninflow = peters_he  # comment\n"),
             Contains("c.toml:3:10: ") &&
                 Contains("; a string must be quoted: inflow = \"peters_he\""));
  CHECK_THAT(ParseErrorOf("[s]\nfile = ../data/a.c81\n"),
             Contains("c.toml:2:") &&
                 Contains("; a string must be quoted: file = \"../data/a.c81\""));
  CHECK_THAT(ParseErrorOf("[s]\nunits = [m, \"m/s\"]\n"),
             Contains("c.toml:2:10: ") && Contains("; a string must be quoted: \"m\""));
  CHECK_THAT(ParseErrorOf("[s]\nx = 9.4 m\n"), !Contains("quoted"));
}

TEST_CASE("config: duplicate keys and tables are errors at the second definition", "[config]") {
  CHECK_THAT(ParseErrorOf("[s]\nx = 1\n\nx = 2\n"),
             Contains("c.toml:4:") && Contains("'x'") &&
                 Contains("a key or a table may be set only once in a file"));
  CHECK_THAT(ParseErrorOf("[s]\n[t]\n[s]\n"),
             Contains("c.toml:3:") && Contains("'s'") && Contains("set only once"));
  CHECK_THAT(ParseErrorOf("[rotor.main]\nr = 1\n[rotor.main]\nr = 2\n"),
             Contains("c.toml:3:") && Contains("set only once"));
}

TEST_CASE("config: the project's rules beyond TOML: finite numbers, keys, sections",
          "[config]") {
  CHECK(ParseErrorOf("[s]\nx = nan\n") ==
        "c.toml:2: [s] x = nan: non-finite numbers (nan, inf) are not allowed; expected a "
        "finite number");
  CHECK(ParseErrorOf("[s]\n\nv_m = [1.0, -inf]\n") ==
        "c.toml:3: [s] v_m = [1.0, -inf]: non-finite numbers (nan, inf) are not allowed; "
        "expected a finite number");
  CHECK_THAT(ParseErrorOf("[s]\nK = [[1, 2], [+inf, 0]]\n"),
             Contains("c.toml:2: [s] K =") && Contains("non-finite"));
  CHECK(ParseErrorOf("# top\nx = 1\n[s]\n") ==
        "c.toml:2: key 'x' is outside any section; add a [section] header above it");
  CHECK(ParseErrorOf("[s]\n2x = 1\n") ==
        "c.toml:2: [s] invalid key '2x': expected letters, digits and '_', starting with a "
        "letter or '_' (e.g. radius_m)");
  CHECK_THAT(ParseErrorOf("[s]\n\"a b\" = 1\n"), Contains("c.toml:2: [s] invalid key 'a b'"));
  CHECK_THAT(ParseErrorOf("[rotor-main]\nx = 1\n"),
             Contains("c.toml:1: invalid section name [rotor-main]"));
  CHECK_THAT(ParseErrorOf("[s]\nx = 1\n[[point]]\nv = 1\n"),
             Contains("c.toml:3: [[point]]: arrays of tables are not supported; write one "
                      "[point.<label>] section per entry"));
  CHECK_THAT(ParseErrorOf("[s]\nx = 1\n[[s.p]]\nv = 1\n"), Contains("[[s.p]]: arrays of tables"));
}

TEST_CASE("config: dotted keys and inline tables are sections too", "[config]") {
  const auto doc = ConfigDocument::ParseString(
      "[rotor]\nmain.radius_m = 9.4\ntail = { radius_m = 1.5, num_blades = 5 }\n", "e.toml");
  CHECK(doc.SectionNames() == std::vector<std::string>{"rotor.main", "rotor.tail"});
  CHECK(doc.Section("rotor.main").GetDouble("radius_m") == 9.4);
  CHECK(doc.Section("rotor.tail").GetInt("num_blades", 1, 8) == 5);
  const std::string message = ErrorOf([&] { doc.CheckAllConsumed(); });
  CHECK(message == "e.toml:3: [rotor.tail] unknown key 'radius_m'; known keys: num_blades");
}

TEST_CASE("config: comments, CRLF, strings with '#' and escapes, signs and exponents",
          "[config]") {
  const auto doc = ConfigDocument::ParseString(
      "# header\r\n[s]\r\nname = \"a # b \\\"q\\\"\" # comment\r\nx = +1.5e-3\r\n"
      "y = -0.5\r\nlist = [\"a\", 'b', \"3\"]\r\ncompact=[[1,2]]#c\r\nz = 1_000\r\n"
      "multi = [\r\n  1,  # one\r\n  2,\r\n]\r\n",
      "d.toml");
  const auto& s = doc.Section("s");
  CHECK(s.GetString("name") == "a # b \"q\"");
  CHECK(s.GetDouble("x") == 1.5e-3);
  CHECK(s.GetDouble("y") == -0.5);
  CHECK(s.GetInt("z", 0, 10000) == 1000);
  CHECK(s.GetStringList("list") == std::vector<std::string>{"a", "b", "3"});
  CHECK(s.Keys() ==
        std::vector<std::string>{"name", "x", "y", "list", "compact", "z", "multi"});
  CHECK(s.GetMatrix("compact", 1, 2)(0, 1) == 2.0);
  CHECK(s.GetDoubleList("multi", 2) == std::vector<double>{1.0, 2.0});
  // The value as TOML text, in its canonical form.
  CHECK(s.MakeError("x", "must be less than y").what() ==
        std::string("d.toml:4: [s] x = 0.0015: must be less than y"));
  CHECK(s.MakeError("nokey", "needs x").what() == std::string("d.toml:2: [s] nokey: needs x"));
  CHECK(s.MakeSectionError("is odd").what() == std::string("d.toml:2: [s] is odd"));
  const ConfigValue& v = s.GetValue("compact");
  CHECK(v.kind == ConfigValue::Kind::kList);
  CHECK(v.ToText() == "[[1, 2]]");
  doc.CheckAllConsumed();
}

TEST_CASE("config: FormatConfigNumber and FormatConfigString read back exactly", "[config]") {
  CHECK(common::FormatConfigNumber(1.0) == "1.0");
  CHECK(common::FormatConfigNumber(-3.0) == "-3.0");
  CHECK(common::FormatConfigNumber(1e-5) == "1e-05");
  CHECK(common::FormatConfigNumber(0.1) == "0.1");
  const double values[] = {0.0,
                           -0.0,
                           1.0,
                           1e-5,
                           0.1,
                           1.0 / 3.0,
                           -2.58,
                           1e20,
                           1.2345678901234568e20,  // "123456789012345680000": too big for int64
                           9007199254740993.0,
                           std::numeric_limits<double>::min(),
                           std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::max(),
                           -std::numeric_limits<double>::max(),
                           21.89};
  auto key = [](std::size_t i) {
    std::string k = "x";
    k += std::to_string(i);
    return k;
  };
  std::string text = "[s]\n";
  for (std::size_t i = 0; i < std::size(values); ++i) {
    text += key(i);
    text += " = ";
    text += common::FormatConfigNumber(values[i]);
    text += "\n";
  }
  const std::string tricky = "a \"b\" \\ c\td\ne\x01 \x7f #";
  text += "text = " + common::FormatConfigString(tricky) + "\n";
  const auto doc = ConfigDocument::ParseString(text, "n.toml");
  const auto& s = doc.Section("s");
  for (std::size_t i = 0; i < std::size(values); ++i) {
    INFO(common::FormatConfigNumber(values[i]));
    const double back = s.GetDouble(key(i));
    CHECK(back == values[i]);
    CHECK(std::signbit(back) == std::signbit(values[i]));
    CHECK(s.GetValue(key(i)).kind == ConfigValue::Kind::kFloat);
  }
  CHECK(s.GetString("text") == tricky);
  CHECK_NOTHROW(doc.CheckAllConsumed());
}

TEST_CASE("config: ParseFile reads a file and reports unreadable paths", "[config]") {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("common_config_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = (dir / "a.toml").string();
  {
    std::ofstream out(path);
    out << "[s]\nx_m = 2\nbad = 1\n";
  }
  const auto doc = ConfigDocument::ParseFile(path);
  CHECK(doc.path() == path);
  CHECK(doc.Section("s").GetDouble("x_m") == 2.0);
  CHECK(doc.ResolvePath("b.csv") == (dir / "b.csv").string());
  CHECK(ErrorOf([&] { doc.CheckAllConsumed(); }) ==
        path + ":3: [s] unknown key 'bad'; known keys: x_m");
  CHECK_THAT(ErrorOf([&] { ConfigDocument::ParseFile((dir / "missing.toml").string()); }),
             Contains("missing.toml': No such file or directory"));
  {
    std::ofstream out(path);
    out << "[s]\nx_m = two\n";
  }
  CHECK_THAT(ErrorOf([&] { ConfigDocument::ParseFile(path); }),
             Contains(path + ":2:") && Contains("x_m = \"two\""));
  std::filesystem::remove_all(dir);
}
