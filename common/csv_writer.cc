#include "common/csv_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>

#include "common/error.h"
#include "common/file_io.h"
#include "common/text.h"

namespace common {

namespace {

bool IsColumnName(std::string_view s) {
  if (s.empty() || !((s[0] >= 'a' && s[0] <= 'z') || (s[0] >= 'A' && s[0] <= 'Z'))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '_';
  });
}

std::string Trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return std::string(s.substr(first, last - first + 1));
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = line.find(',', begin);
    fields.push_back(line.substr(begin, comma == std::string_view::npos ? line.npos : comma - begin));
    if (comma == std::string_view::npos) return fields;
    begin = comma + 1;
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
CsvWriter::CsvWriter(const std::string& path, std::vector<std::string> column_names)
    : path_(path), column_names_(std::move(column_names)) {
  if (column_names_.empty()) throw std::invalid_argument("CsvWriter '" + path + "': no columns");
  for (std::size_t i = 0; i < column_names_.size(); ++i) {
    const std::string& name = column_names_[i];
    if (!IsColumnName(name))
      throw std::invalid_argument("CsvWriter '" + path + "': invalid column name '" + name +
                                  "'; expected letters, digits and '_' ending in a unit, e.g. "
                                  "u_m_per_s");
    if (std::find(column_names_.begin(), column_names_.begin() + static_cast<long>(i), name) !=
        column_names_.begin() + static_cast<long>(i))
      throw std::invalid_argument("CsvWriter '" + path + "': duplicate column name '" + name + "'");
  }
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError("cannot create CSV file '" + path + "': " + std::strerror(errno));
  std::string header;
  for (std::size_t i = 0; i < column_names_.size(); ++i)
    header += (i > 0 ? "," : "") + column_names_[i];
  header += '\n';
  WriteAll(header);
}

CsvWriter::~CsvWriter() {
  if (fd_ >= 0) ::close(fd_);
}

CsvWriter::CsvWriter(CsvWriter&& other) noexcept
    : path_(std::move(other.path_)),
      column_names_(std::move(other.column_names_)),
      fd_(other.fd_),
      num_rows_(other.num_rows_) {
  other.fd_ = -1;
}

CsvWriter& CsvWriter::operator=(CsvWriter&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(other.path_);
    column_names_ = std::move(other.column_names_);
    fd_ = other.fd_;
    num_rows_ = other.num_rows_;
    other.fd_ = -1;
  }
  return *this;
}

void CsvWriter::WriteAll(std::string_view text) {
  // One write() for the whole row; the loop only continues after a signal or a partial write
  // (which for regular files happens only when the disk is full).
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + written, text.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("CSV file '" + path_ + "': write failed: " + std::strerror(errno));
    }
    written += static_cast<std::size_t>(n);
  }
}

void CsvWriter::WriteRow(std::span<const double> values) {
  if (fd_ < 0) throw std::logic_error("CsvWriter '" + path_ + "': WriteRow after Close");
  if (values.size() != column_names_.size())
    throw std::invalid_argument("CsvWriter '" + path_ + "': row has " +
                                std::to_string(values.size()) + " values, expected " +
                                std::to_string(column_names_.size()) + " (one per column)");
  std::string row;
  row.reserve(values.size() * 24);
  char buf[64];
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) row += ',';
    const auto r = std::to_chars(buf, buf + sizeof(buf), values[i]);
    row.append(buf, r.ptr);
  }
  row += '\n';
  WriteAll(row);
  ++num_rows_;
}

void CsvWriter::Close() {
  if (fd_ >= 0) {
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0)
      throw std::runtime_error("CSV file '" + path_ + "': close failed: " + std::strerror(errno));
  }
}

// ---------------------------------------------------------------------------------------------
CsvTable CsvTable::ReadFile(const std::string& path) {
  return ParseString(ReadTextFile(path), path);
}

CsvTable CsvTable::ParseString(std::string_view text, std::string source_name) {
  CsvTable t;
  t.source_name_ = std::move(source_name);
  const std::string& src = t.source_name_;
  std::vector<std::string_view> lines;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(begin, end - begin);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    begin = end + 1;
  }
  if (lines.empty() || Trim(lines[0]).empty())
    throw InputError(src + ":1: missing header row; expected column names such as time_s,u_m_per_s");
  const auto header = SplitFields(lines[0]);
  for (std::size_t j = 0; j < header.size(); ++j) {
    std::string name = Trim(header[j]);
    if (name.size() >= 2 && name.front() == '"' && name.back() == '"')
      name = name.substr(1, name.size() - 2);
    if (name.empty())
      throw InputError(src + ":1: column " + std::to_string(j + 1) + ": empty column name");
    if (std::find(t.column_names_.begin(), t.column_names_.end(), name) != t.column_names_.end())
      throw InputError(src + ":1: column " + std::to_string(j + 1) + ": duplicate column name '" +
                       name + "'");
    t.column_names_.push_back(std::move(name));
  }
  t.columns_.resize(t.column_names_.size());
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::string where = src + ":" + std::to_string(i + 1) + ": ";
    if (Trim(lines[i]).empty()) {
      const bool only_blank_after = std::all_of(lines.begin() + static_cast<long>(i), lines.end(),
                                                [](std::string_view l) { return Trim(l).empty(); });
      if (only_blank_after) break;  // trailing blank lines
      throw InputError(where + "empty line inside the table");
    }
    const auto fields = SplitFields(lines[i]);
    if (fields.size() != t.column_names_.size())
      throw InputError(where + "row has " + std::to_string(fields.size()) + " fields, expected " +
                       std::to_string(t.column_names_.size()) + " (one per header column)");
    for (std::size_t j = 0; j < fields.size(); ++j) {
      const std::string field = Trim(fields[j]);
      std::optional<double> x = ParseFiniteDouble(field);
      if (!x) {
        if (field == "nan" || field == "NaN") x = std::numeric_limits<double>::quiet_NaN();
        else if (field == "inf" || field == "Inf") x = std::numeric_limits<double>::infinity();
        else if (field == "-inf" || field == "-Inf") x = -std::numeric_limits<double>::infinity();
      }
      if (!x)
        throw InputError(where + "column " + std::to_string(j + 1) + " '" + t.column_names_[j] +
                         "': '" + Abbreviate(field, 40) + "' is not a number");
      t.columns_[j].push_back(*x);
    }
    ++t.num_rows_;
  }
  return t;
}

bool CsvTable::HasColumn(const std::string& name) const {
  return std::find(column_names_.begin(), column_names_.end(), name) != column_names_.end();
}

const std::vector<double>& CsvTable::Column(const std::string& name) const {
  const auto it = std::find(column_names_.begin(), column_names_.end(), name);
  if (it == column_names_.end()) {
    std::string all;
    for (const auto& c : column_names_) all += (all.empty() ? "" : ", ") + c;
    throw InputError(source_name_ + ": no column '" + name + "'" + DidYouMean(name, column_names_) +
                     "; columns: " + Abbreviate(all, 300));
  }
  return columns_[static_cast<std::size_t>(it - column_names_.begin())];
}

Eigen::VectorXd CsvTable::ColumnVector(const std::string& name) const {
  const auto& c = Column(name);
  return Eigen::Map<const Eigen::VectorXd>(c.data(), static_cast<Eigen::Index>(c.size()));
}

}  // namespace common
