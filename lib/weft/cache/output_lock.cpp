#include "weft/cache/output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <nlohmann/json.hpp>

#include "weft/cache/ensure_directory.hpp"
#include "weft/core/error.hpp"
#include "weft/core/host.hpp"

namespace weft::cache {
namespace {

// The file's content (a lock file is a line of JSON; more than 4 KiB is not one of ours, and is cut).
std::string content_of(int fd) {
  std::string text(4096, '\0');
  ssize_t n = 0;
  while ((n = pread(fd, text.data(), text.size(), 0)) < 0 && errno == EINTR) {
  }
  text.resize(n > 0 ? size_t(n) : 0);
  return text;
}

// The holder a lock file's text names; pid 0 when it names none (an empty file: its writer died between creating
// and writing it).
LockHolder holder_of(const std::string& text) {
  LockHolder h;
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return h;
  if (j.contains("pid") && j["pid"].is_number_integer()) h.pid = j["pid"].get<long long>();
  if (j.contains("host") && j["host"].is_string()) h.host = j["host"].get<std::string>();
  if (j.contains("started") && j["started"].is_string()) h.started = j["started"].get<std::string>();
  return h;
}

std::string describe(const LockHolder& h) {
  return "pid " + std::to_string(h.pid) + " on host " + (h.host.empty() ? "?" : h.host) + ", started " +
         (h.started.empty() ? "?" : h.started);
}

bool is_same_file(int fd, const std::string& path) {
  struct stat a {};
  struct stat b {};
  return fstat(fd, &a) == 0 && stat(path.c_str(), &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

}  // namespace

OutputLock::OutputLock(const std::string& dir) : path_(dir + "/" + kLockFileName) {
  ensure_directory(dir);
  // A holder that finishes removes the file: a run that opened it just before then locks a removed file, and must
  // lock the one now at the path instead (each retry follows another run's whole life, so a few suffice).
  for (int attempt = 0;; ++attempt) {
    fd_ = open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw IoError("cannot create lock file '" + path_ + "': " + std::strerror(errno));
    int status = 0;
    while ((status = flock(fd_, LOCK_EX | LOCK_NB)) != 0 && errno == EINTR) {
    }
    if (status != 0) {
      const int error = errno;
      const LockHolder holder = holder_of(content_of(fd_));
      close(fd_);
      fd_ = -1;
      if (error != EWOULDBLOCK)
        throw IoError("cannot lock '" + path_ + "': " + std::strerror(error) +
                      " (weft takes an flock(2) on it so that two runs never write into one folder)");
      throw IoError("output folder '" + dir + "' is in use by another weft run (" +
                    (holder.pid > 0 ? describe(holder) : std::string("which has not written its pid yet")) +
                    "; lock file '" + path_ + "'): wait for it to end, or give this run another output folder");
    }
    if (is_same_file(fd_, path_)) break;
    close(fd_);
    fd_ = -1;
    if (attempt == 100) throw IoError("cannot lock '" + path_ + "': it is removed and created again all the time");
  }
  // Still there, not held: its run was killed (or, from another host, its lock is not seen here). An empty file is
  // the one just created (or one whose run was killed between creating and writing it): nothing to say.
  const std::string stale = content_of(fd_);
  if (!stale.empty()) {
    const LockHolder old = holder_of(stale);
    const std::string host = host_name();
    if (old.pid <= 0) {
      notice_ = "took over the lock file '" + path_ + "', which names no holder (its run was killed while writing it?)";
    } else if (old.host == host) {
      notice_ =
          "took over the lock file '" + path_ + "' of a run that ended without releasing it (" + describe(old) + ")";
    } else {
      notice_ = "took over the lock file '" + path_ + "' left by " + describe(old) +
                ", which no process holds as seen from " + host + "; if that run still goes on " + old.host +
                ", this file system does not share locks between hosts: stop one of the two";
    }
  }
  const nlohmann::json me = {{"pid", static_cast<long long>(getpid())}, {"host", host_name()}, {"started", utc_now()}};
  const std::string text = me.dump() + "\n";
  if (ftruncate(fd_, 0) != 0 || pwrite(fd_, text.data(), text.size(), 0) != ssize_t(text.size())) {
    const int error = errno;
    close(fd_);
    fd_ = -1;
    throw IoError("cannot write lock file '" + path_ + "': " + std::strerror(error));
  }
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  // Removed while still held, so that no other run can lock this file and then find it gone; only when the path is
  // still this file (someone may have removed it and another run created a new one).
  if (is_same_file(fd_, path_)) unlink(path_.c_str());
  close(fd_);
}

}  // namespace weft::cache
