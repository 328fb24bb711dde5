#include "common/file_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "common/error.h"

namespace common {

std::string ReadTextFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError("cannot read '" + path + "': it is a folder, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read '" + path + "': " + std::strerror(errno));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError("cannot read '" + path + "': read error");
  return buffer.str();
}

namespace {

std::atomic<unsigned> temp_counter{0};

std::string ErrnoText() { return std::strerror(errno); }

// fsync of a file or folder by name; false (errno set) on failure.
bool SyncPath(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  const int saved = errno;
  ::close(fd);
  errno = saved;
  return ok;
}

}  // namespace

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)),
      temp_path_(path_ + ".tmp." + std::to_string(::getpid()) + "." +
                 std::to_string(temp_counter.fetch_add(1))) {
  out_.open(temp_path_, std::ios::binary | std::ios::trunc);
  if (!out_)
    throw InputError("cannot write '" + path_ + "': cannot create temporary file '" +
                     temp_path_ + "': " + ErrnoText());
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(temp_path_.c_str());
  }
}

void AtomicFile::Commit() {
  auto fail = [&](const std::string& what) {
    const std::string reason = ErrnoText();
    out_.close();
    std::remove(temp_path_.c_str());
    committed_ = true;  // nothing left to clean up
    throw std::runtime_error("cannot write '" + path_ + "': " + what + ": " + reason);
  };
  errno = 0;
  out_.flush();
  if (!out_) fail("write to '" + temp_path_ + "' failed");
  out_.close();
  if (out_.fail()) fail("close of '" + temp_path_ + "' failed");
  if (!SyncPath(temp_path_, O_RDONLY)) fail("fsync of '" + temp_path_ + "' failed");
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0)
    fail("rename of '" + temp_path_ + "' failed");
  committed_ = true;
  // Make the rename itself durable (best effort: some file systems refuse a folder fsync).
  const std::filesystem::path parent = std::filesystem::path(path_).parent_path();
  SyncPath(parent.empty() ? std::string(".") : parent.string(), O_RDONLY | O_DIRECTORY);
}

void WriteFileAtomically(const std::string& path, std::string_view contents) {
  AtomicFile file(path);
  file.stream().write(contents.data(), static_cast<std::streamsize>(contents.size()));
  file.Commit();
}

}  // namespace common
