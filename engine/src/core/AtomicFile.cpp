#include "rover/core/AtomicFile.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <functional>
#include <sstream>
#include <thread>
#include <type_traits>

#include "rover/core/Error.hpp"
#include "rover/core/FileSync.hpp"

namespace rover {

namespace {
// strerror_r comes in two flavours: XSI returns int and fills the buffer, GNU
// returns a char* that may point elsewhere. Overloads pick whichever the C
// library declares.
[[maybe_unused]] const char* strerrorResult(int rc, const char* buffer) { return rc == 0 ? buffer : "unknown error"; }
[[maybe_unused]] const char* strerrorResult(const char* message, const char*) { return message; }

}  // namespace

namespace detail {

unsigned long long nextTemporaryNumber() {
  static std::atomic<unsigned long long> counter{0};
  return counter.fetch_add(1, std::memory_order_relaxed);
}

void syncPath(const std::filesystem::path& path, bool directory) {
  const int fd = ::open(path.c_str(), (directory ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace detail

std::string errnoMessage(int errnum) {
  char buffer[256] = {0};
  return strerrorResult(::strerror_r(errnum, buffer, sizeof buffer), buffer);
}

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  if (path_.has_parent_path()) {
    // The directory of an output path the user gave: failing to create it is
    // bad input (exit 2), e.g. /proc/x as root, which passes access() checks.
    std::error_code ec;
    std::filesystem::create_directories(path_.parent_path(), ec);
    if (ec)
      throw InputError(path_.string(), 0, "",
                       "cannot create the directory " + path_.parent_path().string() + " (" + ec.message() + ")");
  }
  tmp_ = path_;
  // Unique per process (pid), per thread (id hash) and per object (counter).
  tmp_ += ".tmp." + std::to_string(::getpid()) + "." +
          std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()) % 1000000007ULL) + "." +
          std::to_string(detail::nextTemporaryNumber());
  out_.open(tmp_, std::ios::out | std::ios::trunc);
  if (!out_) throw Error("cannot write " + tmp_.string() + ": " + errnoMessage(errno));
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  if (!out_) throw Error("write failed: " + tmp_.string());
  out_.close();
  // fsync so that a crash after the rename cannot expose an empty file.
  detail::syncPath(tmp_, false);
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw Error("cannot rename " + tmp_.string() + " to " + path_.string() + ": " + errnoMessage(ec.value()));
  committed_ = true;
  detail::syncPath(path_.has_parent_path() ? path_.parent_path() : std::filesystem::path("."), true);
}

void writeFileAtomic(const std::filesystem::path& path, std::string_view content) {
  AtomicFile f(path);
  f.stream() << content;
  f.commit();
}

std::string readTextFile(const std::filesystem::path& path) {
  // An ifstream opens a directory without error and reads it as empty: a
  // study given --config DIR ran on its defaults (tests/badinput).
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path.string(), 0, "", "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "", "cannot open: " + errnoMessage(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace rover
