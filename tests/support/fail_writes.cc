// An LD_PRELOAD shim for the fault-injection tests: writes to files whose
// path contains $AGRL_FAIL_MATCH fail with $AGRL_FAIL_ERRNO (ENOSPC or EIO)
// from the $AGRL_FAIL_AFTER-th such write on (0: the first). Other writes
// (the terminal, other files) pass through.
#include <dlfcn.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

extern "C" {

static long g_count = 0;

int should_fail(int fd) {
  const char* match = getenv("AGRL_FAIL_MATCH");
  if (match == NULL || fd <= 2) return 0;
  char link[64], path[PATH_MAX];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  ssize_t n = readlink(link, path, sizeof path - 1);
  if (n <= 0) return 0;
  path[n] = '\0';
  if (strstr(path, match) == NULL) return 0;
  const char* after = getenv("AGRL_FAIL_AFTER");
  long limit = after ? atol(after) : 0;
  if (g_count++ < limit) return 0;
  const char* e = getenv("AGRL_FAIL_ERRNO");
  errno = e && strcmp(e, "EIO") == 0 ? EIO : ENOSPC;
  return 1;
}

ssize_t write(int fd, const void* buf, size_t count) {
  static ssize_t (*real)(int, const void*, size_t) = NULL;
  if (!real) real = (ssize_t(*)(int, const void*, size_t))dlsym(RTLD_NEXT, "write");
  if (should_fail(fd)) return -1;
  return real(fd, buf, count);
}

ssize_t pwrite(int fd, const void* buf, size_t count, off_t offset) {
  static ssize_t (*real)(int, const void*, size_t, off_t) = NULL;
  if (!real) real = (ssize_t(*)(int, const void*, size_t, off_t))dlsym(RTLD_NEXT, "pwrite");
  if (should_fail(fd)) return -1;
  return real(fd, buf, count, offset);
}

ssize_t pwrite64(int fd, const void* buf, size_t count, off_t offset) {
  static ssize_t (*real)(int, const void*, size_t, off_t) = NULL;
  if (!real) real = (ssize_t(*)(int, const void*, size_t, off_t))dlsym(RTLD_NEXT, "pwrite64");
  if (should_fail(fd)) return -1;
  return real(fd, buf, count, offset);
}

ssize_t writev(int fd, const struct iovec* iov, int n) {
  static ssize_t (*real)(int, const struct iovec*, int) = NULL;
  if (!real) real = (ssize_t(*)(int, const struct iovec*, int))dlsym(RTLD_NEXT, "writev");
  if (should_fail(fd)) return -1;
  return real(fd, iov, n);
}

}  // extern "C"
