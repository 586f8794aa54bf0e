#pragma once
// agrl::base: writing a whole file so that readers see the old file or the
// new one, never a part: a temporary name beside it, every write checked,
// fsync, rename. On failure the temporary is removed, the previous file is
// untouched, and the error names the path and the OS's reason.

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "base/printable.h"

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
    // Only regular files are temporaries of agrl's; a link is left alone
    // (and refused when it is in the way).
    if (!it->is_regular_file(ec) || it->is_symlink(ec)) continue;
    std::error_code rm;
    fs::remove(it->path(), rm);
  }
}

/// Creates the temporary `tmp` for writing, exclusively and without
/// following a link: a planted link or file there is refused with a message
/// naming it. A regular file of this process's own pid is a temporary that
/// an earlier process with the same pid left behind (a kill -9): it is
/// removed first. Returns the descriptor, or -1 with `*why` set.
inline int CreateTemporary(const std::string& tmp, std::string* why) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0) return fd;
    const int err = errno;
    struct stat st;
    if (err == EEXIST && ::lstat(tmp.c_str(), &st) == 0) {
      if (S_ISREG(st.st_mode) && attempt == 0 && st.st_uid == ::geteuid()) {
        ::unlink(tmp.c_str());  // stale: our pid, an earlier process
        continue;
      }
      *why = Printable(tmp) + " already exists and is " +
             (S_ISLNK(st.st_mode) ? "a symbolic link" : "not a file of agrl's") +
             " (agrl writes its temporaries itself and follows no link it did not make; "
             "remove it)";
      return -1;
    }
    *why = std::string(std::strerror(err)) + " (creating " + Printable(tmp) + ")";
    return -1;
  }
  *why = Printable(tmp) + " keeps reappearing";
  return -1;
}

/// Opens (creating it if needed) the lock file `path` for flock: never
/// through a symbolic link, and only a regular file. Returns the descriptor,
/// or -1 with `*why` set.
inline int OpenLockFile(const std::string& path, std::string* why) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    *why = err == ELOOP ? Printable(path) +
                              " is a symbolic link; agrl takes its lock only on a file it "
                              "made (remove the link)"
                        : "cannot create " + Printable(path) + ": " + std::strerror(err);
    return -1;
  }
  struct stat st;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    *why = Printable(path) + " is not a regular file; agrl takes its lock only on a file it made";
    return -1;
  }
  return fd;
}

inline void WriteFileBytes(const std::string& path, const void* data, size_t size) {
  RemoveStaleTemporaries(path);
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  auto fail = [&](const std::string& what, int err) {
    std::remove(tmp.c_str());
    throw WriteError("cannot write " + Printable(path) + ": " + std::strerror(err) +
                     (what.empty() ? "" : " (" + what + ")") +
                     "; the previous file, if any, is unchanged");
  };
  std::string why;
  const int fd = CreateTemporary(tmp, &why);
  if (fd < 0) throw WriteError("cannot write " + Printable(path) + ": " + why);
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
