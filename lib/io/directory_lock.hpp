#pragma once
// One run at a time in a run directory (docs/cli.md, locks): an exclusive flock(2) on a
// lock file, held for the lifetime of the object. The kernel drops the lock when the
// holder exits, however it exits (a killed run never blocks a resume); the file keeps the
// holder's pid so that a refused run can name it.
#include <string>

namespace granpack {

class DirectoryLock {
 public:
  // Locks `lock_file` (created if missing), without waiting: throws InputError "USER:
  // LOCK_FILE is locked by process PID (another granpack run into the same place): wait
  // for it to end, or use another output" when another process holds it. With
  // remove_on_release, the file is unlinked when the lock is released (for a lock beside
  // an output file, rather than inside a run directory).
  DirectoryLock(const std::string& lock_file, const std::string& user,
                bool remove_on_release = false);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

  // The lock of run directory DIR: DIR/.granpack.lock.
  static std::string file_in(const std::string& dir);

 private:
  std::string path_;
  int fd_ = -1;
  bool remove_on_release_ = false;
};

}  // namespace granpack
