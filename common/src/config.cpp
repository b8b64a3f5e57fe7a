#include "rgbd/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#ifndef RGBD_SOURCE_CONFIG_DIR
#define RGBD_SOURCE_CONFIG_DIR "config"
#endif
#ifndef RGBD_BUILD_DIR
#define RGBD_BUILD_DIR ""
#endif
#ifndef RGBD_INSTALLED_CONFIG_DIR
#define RGBD_INSTALLED_CONFIG_DIR "/etc/rgbd"
#endif

namespace rgbd {
namespace {

std::string optionName(std::string key) {
  for (char& c : key)
    if (c == '_') c = '-';
  return key;
}

void flatten(const YAML::Node& node, const std::string& prefix, std::vector<CLI::ConfigItem>& out) {
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) throw CLI::ConversionError("config keys must be plain names");
    const std::string key = optionName(kv.first.as<std::string>());
    const std::string name = prefix.empty() ? key : prefix + "-" + key;
    const YAML::Node& value = kv.second;
    CLI::ConfigItem item;
    item.name = name;
    if (value.IsMap()) {
      flatten(value, name, out);
      continue;
    }
    if (value.IsSequence()) {
      for (const auto& element : value) {
        if (!element.IsScalar())
          throw CLI::ConversionError("config key '" + name + "': lists may hold plain values only");
        item.inputs.push_back(element.as<std::string>());
      }
    } else if (value.IsScalar()) {
      item.inputs.push_back(value.as<std::string>());
    } else {
      continue;  // `key:` with no value leaves the default
    }
    out.push_back(std::move(item));
  }
}

}  // namespace

std::vector<CLI::ConfigItem> YamlConfig::from_config(std::istream& input) const {
  YAML::Node root;
  try {
    root = YAML::Load(input);
  } catch (const YAML::Exception& e) {
    throw CLI::ConversionError(std::string("config is not valid YAML: ") + e.what());
  }
  std::vector<CLI::ConfigItem> items;
  if (root.IsNull()) return items;
  if (!root.IsMap()) throw CLI::ConversionError("config must be a YAML map of option names to values");
  try {
    flatten(root, "", items);
  } catch (const YAML::Exception& e) {
    throw CLI::ConversionError(std::string("config holds a value that is not plain text: ") + e.what());
  }
  return items;
}

std::string YamlConfig::to_config(const CLI::App* app, bool default_also, bool, std::string) const {
  std::string out;
  for (const CLI::Option* opt : app->get_options()) {
    if (opt->get_lnames().empty() || !opt->get_configurable()) continue;
    const std::string name = opt->get_lnames().front();
    if (name == "help" || name == "config" || name == "print-config") continue;
    std::vector<std::string> values = opt->reduced_results();
    if (values.empty() && default_also && !opt->get_default_str().empty()) values = {opt->get_default_str()};
    if (values.empty()) continue;
    std::string key = name;
    for (char& c : key)
      if (c == '-') c = '_';
    out += key + ": ";
    if (values.size() == 1 && opt->get_items_expected_max() <= 1) {
      out += values.front();
    } else {
      out += "[";
      for (size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + values[i];
      out += "]";
    }
    out += "\n";
  }
  return out;
}

std::string configDirForProgram(const std::filesystem::path& program) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path build = fs::weakly_canonical(RGBD_BUILD_DIR, ec);
  const fs::path exe = fs::weakly_canonical(program, ec);
  // A program under the build tree (the tests, build/bin) reads the source tree's config/.
  if (!std::string(RGBD_BUILD_DIR).empty()) {
    auto [b, e] = std::mismatch(build.begin(), build.end(), exe.begin(), exe.end());
    if (b == build.end()) return RGBD_SOURCE_CONFIG_DIR;
  }
  return RGBD_INSTALLED_CONFIG_DIR;
}

std::string configDir() {
  if (const char* env = std::getenv("RGBD_CONFIG_DIR"); env && *env) return env;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return RGBD_SOURCE_CONFIG_DIR;  // no /proc: keep the old behaviour
  return configDirForProgram(exe);
}

std::string dataFilePath(const std::string& build_path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(build_path, ec)) return build_path;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return build_path;
  const fs::path installed = exe.parent_path().parent_path() / "share" / "rgbd" / fs::path(build_path).filename();
  return fs::exists(installed, ec) ? installed.string() : build_path;
}

void enableYamlConfig(CLI::App& app, const std::string& module) {
  const std::string default_file = configDir() + "/" + module + ".yaml";
  app.config_formatter(std::make_shared<YamlConfig>());
  app.allow_config_extras(CLI::config_extras_mode::error);
  app.set_config("--config", std::filesystem::exists(default_file) ? default_file : "",
                 "YAML file of option values (keys as the long options, '_' or '-'); flags override it");
  app.add_flag_callback(
      "--print-config",
      [&app]() {
        std::cout << app.config_to_str(true, false);
        throw CLI::Success();
      },
      "Print the effective configuration as YAML and exit");
}

void loadYamlOptions(CLI::App& app, const std::string& yaml_file) {
  app.config_formatter(std::make_shared<YamlConfig>());
  app.allow_config_extras(CLI::config_extras_mode::error);
  app.set_config("--config", yaml_file, "", true);
  try {
    app.parse(std::vector<std::string>{});
  } catch (const CLI::ParseError& e) {
    throw std::runtime_error(yaml_file + ": " + e.what());
  }
}

int parseCommandLine(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << app.get_name() << ": " << e.what() << "\n";
    return e.get_exit_code() == 0 ? 2 : e.get_exit_code();
  }
  return -1;
}

}  // namespace rgbd
