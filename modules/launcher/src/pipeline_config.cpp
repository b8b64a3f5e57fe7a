#include "rgbd/launcher/pipeline_config.hpp"

#include <yaml-cpp/yaml.h>

#include <set>
#include <stdexcept>

namespace rgbd::launcher {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (size_t pos = 0; (pos = s.find(from, pos)) != std::string::npos; pos += to.size()) s.replace(pos, from.size(), to);
  return s;
}

}  // namespace

PipelineConfig loadPipelineConfig(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    fail(path, "cannot be read");
  } catch (const YAML::Exception& e) {
    fail(path, std::string("not valid YAML: ") + e.what());
  }
  if (!root.IsMap()) fail(path, "must be a YAML map");
  static const std::set<std::string> known = {"lcm_url", "private_network", "log_dir", "restart_delay_s",
                                              "quick_exit_s", "restart_delay_max_s", "start_limit",
                                              "stop_timeout_s", "modules"};
  PipelineConfig c;
  try {
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      if (!known.count(key)) fail(path, "unknown key '" + key + "'");
    }
    if (root["lcm_url"]) c.lcm_url = root["lcm_url"].as<std::string>();
    if (root["private_network"]) c.private_network = root["private_network"].as<std::string>();
    if (root["log_dir"]) c.log_dir = root["log_dir"].as<std::string>();
    if (root["restart_delay_s"]) c.restart_delay_s = root["restart_delay_s"].as<double>();
    if (root["stop_timeout_s"]) c.stop_timeout_s = root["stop_timeout_s"].as<double>();
    if (root["quick_exit_s"]) c.quick_exit_s = root["quick_exit_s"].as<double>();
    if (root["restart_delay_max_s"]) c.restart_delay_max_s = root["restart_delay_max_s"].as<double>();
    if (root["start_limit"]) c.start_limit = root["start_limit"].as<int>();
    if (c.private_network != "auto" && c.private_network != "yes" && c.private_network != "no")
      fail(path, "private_network must be auto, yes or no, not '" + c.private_network + "'");
    if (!(c.restart_delay_s >= 0) || !(c.stop_timeout_s > 0)) fail(path, "restart_delay_s and stop_timeout_s must be positive");
    if (!(c.quick_exit_s >= 0) || !(c.restart_delay_max_s >= c.restart_delay_s) || c.start_limit < 0)
      fail(path, "quick_exit_s and start_limit must be >= 0, restart_delay_max_s >= restart_delay_s");
    const YAML::Node modules = root["modules"];
    if (!modules || !modules.IsSequence() || modules.size() == 0) fail(path, "'modules' must be a non-empty list");
    std::set<std::string> names;
    for (size_t i = 0; i < modules.size(); ++i) {
      const YAML::Node m = modules[i];
      const std::string where = "modules[" + std::to_string(i) + "]";
      if (!m.IsMap() || !m["name"] || !m["command"]) fail(path, where + " needs 'name' and 'command'");
      for (const auto& kv : m) {
        const std::string key = kv.first.as<std::string>();
        if (key != "name" && key != "command" && key != "restart" && key != "required")
          fail(path, where + ": unknown key '" + key + "'");
      }
      ModuleSpec spec;
      spec.name = m["name"].as<std::string>();
      if (!names.insert(spec.name).second) fail(path, where + ": module name '" + spec.name + "' appears twice");
      if (!m["command"].IsSequence() || m["command"].size() == 0) fail(path, where + ": 'command' must be a non-empty list");
      for (const auto& arg : m["command"]) spec.command.push_back(arg.as<std::string>());
      if (m["restart"]) spec.restart = m["restart"].as<bool>();
      if (m["required"]) spec.required = m["required"].as<bool>();
      c.modules.push_back(spec);
    }
  } catch (const YAML::Exception& e) {
    fail(path, std::string("a value has the wrong type: ") + e.what());
  }
  return c;
}

std::vector<std::string> expandCommand(const std::vector<std::string>& command,
                                       const std::map<std::string, std::string>& vars) {
  std::vector<std::string> out;
  for (std::string arg : command) {
    for (const auto& [name, value] : vars) arg = replaceAll(arg, "{" + name + "}", value);
    out.push_back(arg);
  }
  return out;
}

std::vector<std::string> expandCommand(const std::vector<std::string>& command, const PipelineConfig& config,
                                       const std::string& config_dir, const std::string& bin_dir) {
  return expandCommand(command, {{"log_dir", config.log_dir}, {"config_dir", config_dir}, {"bin_dir", bin_dir}});
}

}  // namespace rgbd::launcher
