#pragma once
// An exclusive lock on a result file, held for the whole run: the lock file `<path>.lock`
// locked with flock(2). A second run on the same result file is refused (OutputError, exit 3)
// instead of corrupting it; the lock goes with the process, so a killed run leaves at most an
// unlocked `.lock` file behind, which the next run takes over.
#include <string>

namespace io {

class FileLock {
 public:
  // Takes the lock of `path`; OutputError when another process holds it or when the lock file
  // cannot be created (the reason from the operating system included).
  explicit FileLock(const std::string& path);
  ~FileLock();  // removes the lock file, then releases the lock
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

  const std::string& lock_path() const { return lock_path_; }

 private:
  std::string lock_path_;
  int fd_ = -1;
};

}  // namespace io
