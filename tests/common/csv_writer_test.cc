#include "common/csv_writer.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "support/error_of.h"
#include "support/temp_dir.h"

#include "common/error.h"
#include "common/file_io.h"

using common::InputError;
using common::CsvTable;
using common::CsvWriter;
using Catch::Matchers::Contains;

namespace {

using hfm::testing::ErrorOf;

using hfm::testing::TempDir;

}  // namespace

TEST_CASE("csv: rows written are read back exactly, by column name", "[csv]") {
  TempDir dir("hfm_io_csv");
  const std::string path = dir / "run.csv";
  {
    CsvWriter w(path, {"time_s", "u_m_per_s", "theta_deg"});
    for (int i = 0; i < 100; ++i) {
      const double t = 0.01 * i;
      w.WriteRow({t, 10.0 + std::sin(t), -1.0 / 3.0 * t});
    }
    Eigen::VectorXd v(3);
    v << 1.0, 0.1, 1e-300;
    w.WriteRow(v);
    CHECK(w.num_rows() == 101);
    const std::vector<double> row = {2.0, 0.0, 0.0};
    w.WriteRow(row);
    Eigen::VectorXd longer(5);
    longer << 3.0, 0.0, 0.0, 9.0, 9.0;
    w.WriteRow(longer.head(3));
  }
  CHECK(common::ReadTextFile(path).substr(0, 27) == "time_s,u_m_per_s,theta_deg\n");
  const CsvTable t = CsvTable::ReadFile(path);
  CHECK(t.column_names() == std::vector<std::string>{"time_s", "u_m_per_s", "theta_deg"});
  REQUIRE(t.num_rows() == 103);
  for (int i = 0; i < 100; ++i) {
    const double time = 0.01 * i;
    CHECK(t.Column("time_s")[static_cast<std::size_t>(i)] == time);  // exact round trip
    CHECK(t.Column("u_m_per_s")[static_cast<std::size_t>(i)] == 10.0 + std::sin(time));
    CHECK(t.Column("theta_deg")[static_cast<std::size_t>(i)] == -1.0 / 3.0 * time);
  }
  CHECK(t.ColumnVector("theta_deg")[100] == 1e-300);
  CHECK(t.Column("time_s")[102] == 3.0);
}

TEST_CASE("csv: a writer killed mid-run leaves only complete rows", "[csv]") {
  TempDir dir("hfm_io_csv_kill");
  const std::string path = dir / "killed.csv";
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    CsvWriter w(path, {"time_s", "twice_time_s", "pad_nd", "pad2_nd", "pad3_nd"});
    for (long i = 0;; ++i) {
      const double t = 1e-3 * static_cast<double>(i) + 1.0 / 3.0;
      w.WriteRow({t, 2.0 * t, std::sqrt(t), 1.0 / t, t * t});
    }
  }
  // Let the child write a good number of rows, then kill it without warning.
  // (Waits up to 20 s: the build machine may be heavily loaded.)
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline) {
    std::error_code ec;
    if (std::filesystem::file_size(path, ec) > 200000 && !ec) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  REQUIRE(WIFSIGNALED(status));
  const std::string text = common::ReadTextFile(path);
  REQUIRE(!text.empty());
  // A SIGKILL can stop the kernel's copy of a write() at a page boundary (Linux checks for a
  // fatal signal between pages), so the last line may be cut; every line before it is a
  // complete row. (Seen in a clean-clone CI run on the loaded 2-core machine.)
  const std::size_t end_of_complete = text.rfind('\n') + 1;
  const std::string tail = text.substr(end_of_complete);
  CHECK(std::count(tail.begin(), tail.end(), ',') < 5);  // less than one row
  const CsvTable t = CsvTable::ParseString(text.substr(0, end_of_complete), path);
  CHECK(t.num_rows() > 100);
  for (int i = 0; i < t.num_rows(); ++i) {
    const double time = t.Column("time_s")[static_cast<std::size_t>(i)];
    REQUIRE(t.Column("twice_time_s")[static_cast<std::size_t>(i)] == 2.0 * time);
  }
}

TEST_CASE("csv: reader errors name file, line and column", "[csv]") {
  CHECK(ErrorOf([] { CsvTable::ParseString("time_s,u_m_per_s\n0,1\n0.1,abc\n", "r.csv"); }) ==
        "r.csv:3: column 2 'u_m_per_s': 'abc' is not a number");
  CHECK(ErrorOf([] { CsvTable::ParseString("time_s,u_m_per_s\n0,1\n0.1\n", "r.csv"); }) ==
        "r.csv:3: row has 1 fields, expected 2 (one per header column)");
  CHECK(ErrorOf([] { CsvTable::ParseString("time_s,,u\n", "r.csv"); }) ==
        "r.csv:1: column 2: empty column name");
  CHECK(ErrorOf([] { CsvTable::ParseString("a_s,a_s\n", "r.csv"); }) ==
        "r.csv:1: column 2: duplicate column name 'a_s'");
  CHECK(ErrorOf([] { CsvTable::ParseString("", "r.csv"); }) ==
        "r.csv:1: missing header row; expected column names such as time_s,u_m_per_s");
  CHECK(ErrorOf([] { CsvTable::ParseString("t_s\n1\n\n2\n", "r.csv"); }) ==
        "r.csv:3: empty line inside the table");
  const CsvTable t = CsvTable::ParseString("time_s, u_m_per_s\r\n0, 1\r\n1,nan\n\n", "r.csv");
  CHECK(t.num_rows() == 2);
  CHECK(std::isnan(t.Column("u_m_per_s")[1]));
  CHECK(ErrorOf([&] { t.Column("u_m_per"); }) ==
        "r.csv: no column 'u_m_per'; did you mean 'u_m_per_s'?; columns: time_s, u_m_per_s");
  CHECK_THAT(ErrorOf([&] { CsvTable::ReadFile("/nonexistent/x.csv"); }),
             Contains("'/nonexistent/x.csv'"));
}

TEST_CASE("csv: writer misuse and unwritable paths", "[csv]") {
  TempDir dir("hfm_io_csv_misuse");
  CHECK_THROWS_AS(CsvWriter(dir / "a.csv", {"time_s", "time_s"}), std::invalid_argument);
  CHECK_THROWS_AS(CsvWriter(dir / "a.csv", {"time s"}), std::invalid_argument);
  CsvWriter w(dir / "b.csv", {"time_s", "u_m_per_s"});
  CHECK_THROWS_WITH(w.WriteRow({1.0}), Contains("row has 1 values, expected 2"));
  CHECK_THAT(ErrorOf([&] { CsvWriter(dir / "no/such/dir.csv", {"t_s"}); }),
             Contains("cannot create CSV file '") && Contains("No such file or directory"));
}

TEST_CASE("atomic write: replaces the file whole and leaves no temporary", "[csv]") {
  TempDir dir("hfm_io_atomic");
  const std::string path = dir / "trim.json";
  common::WriteFileAtomically(path, "first");
  common::WriteFileAtomically(path, "second, longer contents");
  CHECK(common::ReadTextFile(path) == "second, longer contents");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path)) ++files, (void)entry;
  CHECK(files == 1);
  CHECK_THAT(ErrorOf([&] { common::WriteFileAtomically(dir / "no/dir/x", "x"); }),
             Contains("cannot write '") && Contains("No such file or directory"));
}
