#include "io/directory_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "model/errors.hpp"

namespace granpack {
namespace {

// The pid written in the lock file by its holder, or "unknown".
std::string holder_pid(int fd) {
  char text[32] = {};
  const ssize_t got = ::pread(fd, text, sizeof text - 1, 0);
  std::string pid = got > 0 ? std::string(text, static_cast<std::size_t>(got)) : std::string();
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  return pid.empty() ? "unknown" : pid;
}

// True when `fd` is still the file at `path` (a holder with remove_on_release may have
// unlinked it between our open and our flock: then the lock we got guards nothing).
bool still_at_path(int fd, const std::string& path) {
  struct stat open_file, at_path;
  return ::fstat(fd, &open_file) == 0 && ::stat(path.c_str(), &at_path) == 0 &&
         open_file.st_dev == at_path.st_dev && open_file.st_ino == at_path.st_ino;
}

}  // namespace

std::string DirectoryLock::file_in(const std::string& dir) { return dir + "/.granpack.lock"; }

DirectoryLock::DirectoryLock(const std::string& lock_file, const std::string& user,
                             bool remove_on_release)
    : path_(lock_file), remove_on_release_(remove_on_release) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw InputError(user + ": cannot create the lock " + path_ + ": " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      const std::string pid = holder_pid(fd_);
      ::close(fd_);
      fd_ = -1;
      if (err == EWOULDBLOCK)
        throw InputError(user + ": " + path_ + " is locked by process " + pid +
                         " (another granpack run into the same place): wait for it to end, "
                         "or use another output");
      throw InputError(user + ": cannot lock " + path_ + ": " + std::strerror(err));
    }
    if (still_at_path(fd_, path_)) break;
    ::close(fd_);
    fd_ = -1;
  }
  if (fd_ < 0) throw InputError(user + ": cannot lock " + path_ + ": it keeps being replaced");
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    // The lock holds without the pid; a refused run then says "unknown".
  }
}

DirectoryLock::~DirectoryLock() {
  if (fd_ < 0) return;
  if (remove_on_release_) ::unlink(path_.c_str());  // before the unlock: see still_at_path
  ::close(fd_);  // releases the flock
}

}  // namespace granpack
