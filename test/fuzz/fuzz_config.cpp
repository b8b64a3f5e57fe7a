// The YAML config loader behind every module's --config, on arbitrary text.
#include <sstream>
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
  return 0;
}
