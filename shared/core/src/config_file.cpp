#include "clickgo/core/config_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "clickgo/core/robot_config.hpp"

namespace clickgo::core {
namespace {

std::string kindOf(mode_t mode) {
  if (S_ISDIR(mode)) {
    return "a directory";
  }
  if (S_ISFIFO(mode)) {
    return "a FIFO (named pipe)";
  }
  if (S_ISCHR(mode)) {
    return "a character device";
  }
  if (S_ISBLK(mode)) {
    return "a block device";
  }
  if (S_ISSOCK(mode)) {
    return "a socket";
  }
  return "not a file";
}

std::string sizeText(std::size_t bytes) {
  if (bytes % (std::size_t{1} << 20) == 0) {
    return std::to_string(bytes >> 20) + " MB";
  }
  return std::to_string(bytes) + " bytes";
}

/// Throws unless st describes a regular file within max_bytes.
void checkStat(const std::string& path, const struct stat& st, std::size_t max_bytes) {
  if (!S_ISREG(st.st_mode)) {
    throw ConfigError(path, "",
                      "cannot open the file: it is " + kindOf(st.st_mode) + ", not a regular file");
  }
  if (st.st_size < 0 || static_cast<unsigned long long>(st.st_size) > max_bytes) {
    throw ConfigError(path, "",
                      "the file is " + std::to_string(static_cast<long long>(st.st_size)) +
                          " bytes, over the " + sizeText(max_bytes) +
                          " limit of a configuration file");
  }
}

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) {
      ::close(fd_);
    }
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

std::string readConfigFile(const std::string& path, std::size_t max_bytes) {
  if (path.empty()) {
    throw ConfigError(path, "", "cannot open the file: no file name given");
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    struct stat link {};
    if (err == ENOENT && ::lstat(path.c_str(), &link) == 0 && S_ISLNK(link.st_mode)) {
      throw ConfigError(path, "",
                        "cannot open the file: it is a dangling symbolic link (its target "
                        "does not exist)");
    }
    if (err == ENOENT || err == ENOTDIR) {
      throw ConfigError(path, "", "cannot open the file: it does not exist");
    }
    throw ConfigError(path, "", std::string("cannot open the file: ") + std::strerror(err));
  }
  checkStat(path, st, max_bytes);
  // O_NONBLOCK: if a FIFO replaced the file after stat, open() returns at once instead of
  // waiting for a writer. O_NOCTTY: a terminal never becomes our controlling terminal.
  const Fd fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC));
  if (fd.get() < 0) {
    const int err = errno;
    throw ConfigError(path, "",
                      std::string("cannot open the file (unreadable): ") + std::strerror(err));
  }
  struct stat opened {};
  if (::fstat(fd.get(), &opened) != 0) {
    const int err = errno;
    throw ConfigError(path, "", std::string("cannot read the file: ") + std::strerror(err));
  }
  checkStat(path, opened, max_bytes);
  std::string text;
  text.reserve(static_cast<std::size_t>(opened.st_size));
  std::size_t got = 0;
  // Read at most max_bytes + 1 bytes whatever happens to the file while it is read (it may
  // grow): one byte more than the cap proves it is over.
  std::string chunk(64 * 1024, '\0');
  while (text.size() <= max_bytes) {
    const std::size_t want = std::min(chunk.size(), max_bytes + 1 - text.size());
    const ssize_t n = ::read(fd.get(), chunk.data(), want);
    if (n < 0) {
      if (errno == EINTR) {
        continue;
      }
      const int err = errno;
      throw ConfigError(path, "", std::string("cannot read the file: ") + std::strerror(err));
    }
    if (n == 0) {
      break;
    }
    text.append(chunk.data(), static_cast<std::size_t>(n));
    got += static_cast<std::size_t>(n);
  }
  if (got > max_bytes) {
    throw ConfigError(path, "",
                      "the file grew over the " + sizeText(max_bytes) +
                          " limit of a configuration file while it was read");
  }
  return text;
}

}  // namespace clickgo::core
