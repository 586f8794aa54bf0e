#pragma once
// agrl::base: writing a whole file so that readers see the old file or the
// new one, never a part: a temporary name beside it, every write checked,
// fsync, rename. On failure the temporary is removed, the previous file is
// untouched, and the error names the path and the OS's reason.

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace agrl::base {

class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Removes `<path>.tmp.<pid>...` files beside `path` whose process is gone
/// (left by a kill -9): a later write of the same file cleans up after it.
inline void RemoveStaleTemporaries(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  fs::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  const std::string prefix = target.filename().string() + ".tmp.";
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    size_t i = prefix.size(), j = i;
    while (j < name.size() && name[j] >= '0' && name[j] <= '9') ++j;
    if (j == i || j - i > 9) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(name.substr(i, j - i)));
    if (pid == getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
    std::error_code rm;
    fs::remove(it->path(), rm);
  }
}

inline void WriteFileBytes(const std::string& path, const void* data, size_t size) {
  RemoveStaleTemporaries(path);
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  auto fail = [&](const std::string& what, int err) {
    std::remove(tmp.c_str());
    throw WriteError("cannot write " + path + ": " + std::strerror(err) +
                     (what.empty() ? "" : " (" + what + ")") +
                     "; the previous file, if any, is unchanged");
  };
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    int err = errno;
    throw WriteError("cannot write " + path + ": " + std::strerror(err) + " (creating " + tmp +
                     ")");
  }
  const char* p = static_cast<const char*>(data);
  size_t left = size;
  while (left > 0) {
    // In pieces of at most 64 KiB: a failure can come at any point.
    ssize_t n = ::write(fd, p, left < (size_t{1} << 16) ? left : (size_t{1} << 16));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      int err = n < 0 ? errno : EIO;
      ::close(fd);
      fail("", err);
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    int err = errno;
    ::close(fd);
    fail("fsync", err);
  }
  if (::close(fd) != 0) fail("close", errno);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("rename", errno);
}

}  // namespace agrl::base
