#include "pgmorl/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace pgmorl {

namespace {

std::string osError(int err) { return std::strerror(err); }

// Best effort: makes the rename itself durable (a crash of the machine right after it keeps the new
// name). Some file systems refuse fsync on a folder; the file's own data is already on disk then.
void syncParentDir(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

// Writes all of contents to fd, retrying short writes; false with errno set on failure (a write of
// 0 bytes without an error code is a full disk on every Linux file system).
bool writeAll(int fd, const std::string& contents) {
  const char* p = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = ENOSPC;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

std::string atomicTempPath(const std::string& path) { return path + ".tmp"; }

void writeFileAtomic(const std::string& path_in, const std::string& contents) {
  std::string path = path_in;
  struct stat st;
  if (::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    // a link to a file: the file it names is replaced (as writing through the link would), not the link
    char* real = ::realpath(path.c_str(), nullptr);
    if (real) {
      path = real;
      std::free(real);
    }
  }
  if (::stat(path.c_str(), &st) == 0 && (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode) || S_ISSOCK(st.st_mode))) {
    // a device or pipe (/dev/stdout, a FIFO) cannot be replaced by a rename; it has no old contents
    // to keep either, so it is written directly
    const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) throw std::runtime_error("cannot write " + path_in + ": " + osError(errno));
    const bool ok = writeAll(fd, contents);
    const int err = errno;
    if (::close(fd) != 0 && ok) throw std::runtime_error("cannot write " + path_in + ": " + osError(errno));
    if (!ok) throw std::runtime_error("cannot write " + path_in + ": " + osError(err));
    return;
  }
  const std::string tmp = atomicTempPath(path);
  auto fail = [&](const std::string& what, int err) {
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path_in + ": " + what + osError(err));
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int err = errno;
    // the folder may be missing or unwritable: there is no temporary to remove then
    throw std::runtime_error("cannot write " + path_in + ": cannot create " + tmp + ": " + osError(err));
  }
  if (!writeAll(fd, contents)) {
    const int err = errno;
    ::close(fd);
    fail("", err);
  }
  // a file system with delayed allocation may report a full disk only here
  if (::fsync(fd) != 0 && errno != EINVAL) {
    const int err = errno;
    ::close(fd);
    fail("", err);
  }
  if (::close(fd) != 0) fail("", errno);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    fail("cannot rename " + tmp + " to it: ", err);
  }
  syncParentDir(path);
}

void appendFileAtomic(const std::string& path, const std::string& text) {
  std::string contents;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    if (errno != ENOENT) throw std::runtime_error("cannot append to " + path + ": cannot read it: " + osError(errno));
  } else {
    char buf[65536];
    for (;;) {
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        const int err = errno;
        ::close(fd);
        throw std::runtime_error("cannot append to " + path + ": cannot read it: " + osError(err));
      }
      if (n == 0) break;
      contents.append(buf, static_cast<std::size_t>(n));
    }
    ::close(fd);
  }
  contents += text;
  writeFileAtomic(path, contents);
}

void AtomicFile::commit() {
  if (fail()) throw std::runtime_error("cannot write " + path_ + ": formatting its contents failed");
  writeFileAtomic(path_, str());
}

}  // namespace pgmorl
