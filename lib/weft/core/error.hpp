#pragma once
// User-facing error kinds. Each maps to one documented exit code in apps/weft.
#include <stdexcept>
#include <string>

namespace weft {

/// Exit codes, part of the CLI interface (README.md, "Exit codes").
enum class ExitCode : int {
  kOk = 0,
  kSimulationFailed = 1,
  kBadInput = 2,
  kIoError = 3,
  kQualityCheckFailed = 4,
  kInterrupted = 5,  ///< SIGTERM or SIGINT: the completed frames and their checkpoint are on disk
  kInProgress = 6,   ///< `farm status`: no task failed, but some are still queued or running
  kTimedOut = 124,   ///< `farm wait`: the timeout ran out (124, as timeout(1) exits)
};

/// Bad scene, bad mesh content or bad usage: exit 2. `what()` reads like a compiler message.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file that cannot be read or written: exit 3. `what()` names the path.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The solver could not continue (dt below dt_min): exit 1. Names frame, time and stage.
class SimulationError : public std::runtime_error {
 public:
  SimulationError(const std::string& message, int frame, double time, std::string stage)
      : std::runtime_error(message), frame_(frame), time_(time), stage_(std::move(stage)) {}
  int frame() const { return frame_; }
  double time() const { return time_; }
  const std::string& stage() const { return stage_; }

 private:
  int frame_;
  double time_;
  std::string stage_;
};

}  // namespace weft
