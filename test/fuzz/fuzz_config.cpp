// The YAML config loader behind every module's --config, on arbitrary text:
// through CLI11's stream parser (--config) and through loadYamlOptions (the
// YAML-only loader the cloud-filter and segmenter libraries use).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "rgbd/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  CLI::App app{"fuzz"};
  double leaf = 0.01;
  int order = 2;
  std::string mode = "fast";
  std::vector<double> scales;
  bool flag = false;
  app.add_option("--voxel-leaf-size", leaf)->check(CLI::PositiveNumber);
  app.add_option("--mls-order", order);
  app.add_option("--mode", mode)->check(CLI::IsMember({"fast", "paper"}));
  app.add_option("--scales", scales);
  app.add_flag("--use-flag", flag);
  app.config_formatter(std::make_shared<rgbd::YamlConfig>());
  app.allow_config_extras(CLI::config_extras_mode::error);
  try {
    std::istringstream in(text);
    app.parse_from_stream(in);
  } catch (const CLI::Error&) {
    // A parse or validation error naming the key: the documented outcome.
  }
  static const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("rgbd-fuzz-config-" + std::to_string(getpid()) + ".yaml");
  std::ofstream(file, std::ios::binary).write(text.data(), static_cast<long>(text.size()));
  CLI::App lib{"fuzz-lib"};
  double radius = 0.03;
  std::vector<int> sizes;
  lib.add_option("--radius", radius)->check(CLI::Range(0.001, 1.0));
  lib.add_option("--sizes", sizes);
  try {
    rgbd::loadYamlOptions(lib, file.string());
  } catch (const std::runtime_error&) {
    // "FILE: reason": the documented outcome.
  }
  return 0;
}
