#pragma once
// Starts the pipeline's processes in order, restarts one that dies, stops all.
#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

#include "rgbd/launcher/pipeline_config.hpp"

namespace rgbd::launcher {

struct ProcessState {
  ModuleSpec spec;
  std::vector<std::string> argv;  ///< expanded, program resolved
  std::string log_file;           ///< the process's stdout and stderr
  pid_t pid = -1;                 ///< -1 = not running
  int restarts = 0;
  int64_t started_utime = 0;
  int64_t restart_at_utime = 0;   ///< when to restart it (0 = not scheduled)
  int quick_exits = 0;            ///< deaths in a row within quick_exit_s of a start
  bool given_up = false;          ///< start_limit quick exits in a row: not restarted any more
  std::string last_exit;          ///< e.g. "killed by signal 9"
};

class Supervisor {
 public:
  /// `bin_dir`: where the project's programs are; `env` entries "K=V" are added for every child.
  Supervisor(PipelineConfig config, std::string config_dir, std::string bin_dir, std::vector<std::string> env);
  ~Supervisor();

  /// Starts every module in order; throws std::runtime_error when a required program is missing.
  void startAll();
  /// Reaps children that died and restarts those due; returns lines to print about what happened.
  std::vector<std::string> poll(int64_t now_utime);
  /// SIGTERM to every child in reverse order, SIGKILL after stop_timeout_s.
  void stopAll();

  const std::vector<ProcessState>& processes() const { return processes_; }
  /// A required module given up on (keeps failing at start), or nullptr.
  const ProcessState* givenUpRequired() const;
  /// The program file for a command's first word ("" when not found).
  std::string resolveProgram(const std::string& name) const;

 private:
  void start(ProcessState& p);
  PipelineConfig config_;
  std::string config_dir_, bin_dir_;
  std::vector<std::string> env_;
  std::vector<ProcessState> processes_;
};

}  // namespace rgbd::launcher
