#pragma once
// The pipeline as the launcher sees it: an ordered list of processes, read
// from config/pipeline.yaml.
#include <map>
#include <string>
#include <vector>

namespace rgbd::launcher {

struct ModuleSpec {
  std::string name;                  ///< as in its heartbeat, e.g. "cloud-filter"
  std::vector<std::string> command;  ///< argv; a bare program name is looked up in the build's bin/ first
  bool restart = true;               ///< restart it when it dies
  bool required = true;              ///< false: a missing program is skipped with a warning
};

struct PipelineConfig {
  std::string lcm_url;              ///< "" = resolveLcmUrl("")
  std::string private_network = "auto";  ///< auto | yes | no
  std::string log_dir = "out/run";  ///< {log_dir} in commands expands to this
  double restart_delay_s = 0.5;     ///< wait before restarting a module that died
  /// A module that dies within quick_exit_s of its start is failing to start: each
  /// such exit in a row doubles the wait, up to restart_delay_max_s, and after
  /// start_limit of them in a row (0 = never) it is given up.
  double quick_exit_s = 2.0;
  double restart_delay_max_s = 10.0;
  int start_limit = 5;
  double stop_timeout_s = 3.0;      ///< SIGTERM, then SIGKILL after this long
  std::vector<ModuleSpec> modules;
};

/// Reads and checks a pipeline file; throws std::runtime_error with a one-line
/// reason naming the file and the key.
PipelineConfig loadPipelineConfig(const std::string& path);

/// Replaces every "{name}" of `vars` in every argument.
std::vector<std::string> expandCommand(const std::vector<std::string>& command,
                                       const std::map<std::string, std::string>& vars);

/// Replaces {log_dir}, {config_dir} and {bin_dir} in every argument.
std::vector<std::string> expandCommand(const std::vector<std::string>& command, const PipelineConfig& config,
                                       const std::string& config_dir, const std::string& bin_dir);

}  // namespace rgbd::launcher
