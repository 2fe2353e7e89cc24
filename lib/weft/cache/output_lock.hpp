#pragma once
// <dir>/weft.lock: one run at a time per output folder.
//
// The file holds {"pid": 1234, "host": "node7", "started": "2026-12-22T01:05:22Z"} and is held with flock(2), which
// the kernel releases when the process dies however it dies. A run that ends removes the file; a file that is there
// but not flock-held was left by a killed run and is taken over. flock is advisory and, on some network file
// systems, seen only on the host that took it: a file naming another host is taken over too (its process may be
// dead on that host, as after a node's preemption), with a notice that says so.
#include <string>

namespace weft::cache {

inline constexpr const char* kLockFileName = "weft.lock";

/// Who holds (or last held) an output folder's lock, as its lock file says.
struct LockHolder {
  long long pid = 0;    ///< process id on `host`
  std::string host;     ///< gethostname() of the holder
  std::string started;  ///< UTC start time, ISO 8601
};

/// The lock of one output folder, held until destruction.
class OutputLock {
 public:
  /// Creates `dir` if needed and takes `dir/weft.lock`. IoError (exit 3) naming the folder and the holder's pid, host
  /// and start time when another process holds it, or naming the file when it cannot be created or locked.
  explicit OutputLock(const std::string& dir);
  /// Removes the lock file, then releases the lock.
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  /// What was found and taken over (a stale lock of a dead or unknown process), empty when the folder was free.
  const std::string& notice() const { return notice_; }
  /// the lock file's path
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string notice_;
  int fd_ = -1;
};

}  // namespace weft::cache
