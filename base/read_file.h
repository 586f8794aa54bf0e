#pragma once
// agrl::base: reading a whole input file, bounded. Only a regular file is
// read (a FIFO, a device such as /dev/zero, a socket or a directory is
// refused before a byte is read, and opening never blocks), at most
// `max_bytes` of it, and a failure names the real reason: a missing file,
// a loop of symbolic links, a directory, a permission.

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "base/printable.h"

namespace agrl::base {

/// 64 MiB: far above any task, scene, predicate, key log or config file.
inline constexpr size_t kMaxInputBytes = size_t{64} << 20;

/// "16 MiB", "512 KiB", "900 bytes".
inline std::string ByteSize(size_t n) {
  if (n >= (size_t{1} << 20) && n % (size_t{1} << 20) == 0) return std::to_string(n >> 20) + " MiB";
  if (n >= 1024 && n % 1024 == 0) return std::to_string(n >> 10) + " KiB";
  return std::to_string(n) + " bytes";
}

/// What an errno from opening a file for reading means, in words: the OS's
/// own (ENOENT, ELOOP and EACCES read differently), a directory said as such.
inline std::string OpenReason(int err) {
  if (err == EISDIR) return "it is a directory, expected a file";
  return std::strerror(err);
}

/// Why `path` cannot be opened as an input file ("" when it is a regular
/// file), without the path: for readers that open a file themselves (HDF5,
/// assimp), so that a FIFO never blocks them and a device is never read.
/// `*err` (if given) receives the errno, or 0 when the file is there but not
/// a regular one.
inline std::string RegularFileProblem(const std::string& path, int* err = nullptr) {
  struct stat st;
  if (err) *err = 0;
  if (::stat(path.c_str(), &st) != 0) {
    if (err) *err = errno;
    return OpenReason(errno);
  }
  if (S_ISDIR(st.st_mode)) {
    if (err) *err = EISDIR;
    return "it is a directory, expected a file";
  }
  if (!S_ISREG(st.st_mode)) return "it is not a regular file (a FIFO, a device or a socket)";
  return "";
}

/// Reads the regular file at `path` into `*out`. "" on success, else the
/// reason, a sentence that begins with the printable path ("cannot read
/// P: it is a directory, expected a file"). `*err` (if given) receives the
/// errno when the file could not be opened (EISDIR for a directory), else 0.
inline std::string ReadRegularFile(const std::string& path, std::string* out,
                                   size_t max_bytes = kMaxInputBytes, int* err = nullptr) {
  const std::string name = "cannot read " + Printable(path) + ": ";
  out->clear();
  if (err) *err = 0;
  if (path.empty()) return "cannot read a file with an empty name";
  if (path.find('\0') != std::string::npos) return name + "the name holds a NUL byte";
  // O_NONBLOCK: opening a FIFO with no writer returns at once (it is then
  // refused as a FIFO) instead of waiting for one.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) {
    if (err) *err = errno;
    return name + OpenReason(errno);
  }
  struct stat st;
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    return name + std::strerror(e);
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    if (S_ISDIR(st.st_mode)) {
      if (err) *err = EISDIR;
      return name + "it is a directory, expected a file";
    }
    const char* kind = S_ISDIR(st.st_mode)    ? "a directory"
                       : S_ISFIFO(st.st_mode) ? "a FIFO (named pipe)"
                       : S_ISCHR(st.st_mode)  ? "a character device"
                       : S_ISBLK(st.st_mode)  ? "a block device"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "not a regular file";
    return name + "it is " + kind + ", expected a regular file";
  }
  const auto too_big = [&](size_t seen) {
    return name + "it is larger than agrl reads (" + ByteSize(max_bytes) + "; this one has " +
           (seen > max_bytes ? "more than that" : std::to_string(seen) + " bytes") + ")";
  };
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    ::close(fd);
    return too_big(static_cast<size_t>(st.st_size));
  }
  // Back to blocking reads; a file that grows while it is read is still cut
  // at the limit.
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  out->reserve(static_cast<size_t>(st.st_size));
  char buf[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      out->clear();
      return name + std::strerror(e);
    }
    if (n == 0) break;
    if (out->size() + static_cast<size_t>(n) > max_bytes) {
      ::close(fd);
      out->clear();
      return too_big(max_bytes + 1);
    }
    out->append(buf, static_cast<size_t>(n));
  }
  ::close(fd);
  return "";
}

}  // namespace agrl::base
