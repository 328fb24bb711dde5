// Time-history CSV files: a header row of unit-bearing column names (time_s,u_m_per_s,theta_deg)
// followed by one row of numbers per sample.
//
// CsvWriter writes each row with a single write() system call straight to the file (no
// user-space buffer), so a run that stops at any point leaves a file holding every row written
// so far. A process killed by a signal (SIGKILL) during a write() may leave its last line cut:
// the kernel can stop copying a write at a page boundary; every line before it is complete,
// and CsvTable refuses the cut line by file and line. Numbers are written in the shortest form
// that reads back as exactly the same double.
//
// CsvTable reads such files back (tests, plotting), column by name.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace common {

class CsvWriter {
 public:
  /// Creates (truncates) `path` and writes the header. Column names are
  /// [A-Za-z][A-Za-z0-9_]* and should end in their unit (`time_s`, `mu_nd`); they must be
  /// unique (std::invalid_argument otherwise). Throws InputError naming the path if
  /// the file cannot be created.
  CsvWriter(const std::string& path, std::vector<std::string> column_names);
  ~CsvWriter();
  CsvWriter(CsvWriter&& other) noexcept;
  CsvWriter& operator=(CsvWriter&& other) noexcept;
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// Appends one row; values.size() must equal num_columns() (std::invalid_argument
  /// otherwise, naming expected and got). Non-finite values are written as nan/inf/-inf.
  /// Throws std::runtime_error if the write fails (disk full, ...).
  void WriteRow(std::span<const double> values);
  void WriteRow(std::initializer_list<double> values) {
    WriteRow(std::span<const double>(values.begin(), values.size()));
  }
  void WriteRow(const Eigen::VectorXd& values) {
    WriteRow(std::span<const double>(values.data(), static_cast<std::size_t>(values.size())));
  }

  /// Closes the file (also done by the destructor). Further writes are std::logic_error.
  void Close();

  const std::string& path() const { return path_; }
  int num_columns() const { return static_cast<int>(column_names_.size()); }
  const std::vector<std::string>& column_names() const { return column_names_; }
  long num_rows() const { return num_rows_; }

 private:
  void WriteAll(std::string_view text);

  std::string path_;
  std::vector<std::string> column_names_;
  int fd_ = -1;
  long num_rows_ = 0;
};

/// A CSV file of numbers with a header row, read whole.
class CsvTable {
 public:
  /// Reads a file. Throws InputError naming file, line and column on a malformed file:
  /// a field that is not a number, a row with the wrong number of fields, an empty or
  /// duplicate column name. Fields may be surrounded by spaces; CRLF line ends and a missing
  /// final newline are accepted; nan/inf are read as such.
  static CsvTable ReadFile(const std::string& path);
  static CsvTable ParseString(std::string_view text, std::string source_name);

  const std::string& source_name() const { return source_name_; }
  const std::vector<std::string>& column_names() const { return column_names_; }
  int num_columns() const { return static_cast<int>(column_names_.size()); }
  int num_rows() const { return num_rows_; }
  bool HasColumn(const std::string& name) const;
  /// Values of a column; throws InputError ("file: no column 'u_mp'; did you mean
  /// 'u_m_per_s'? columns: ...") if absent.
  const std::vector<double>& Column(const std::string& name) const;
  Eigen::VectorXd ColumnVector(const std::string& name) const;

 private:
  std::string source_name_;
  std::vector<std::string> column_names_;
  std::vector<std::vector<double>> columns_;
  int num_rows_ = 0;
};

}  // namespace common
