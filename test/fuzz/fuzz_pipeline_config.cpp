// The launcher's pipeline file loader (config/pipeline.yaml) on arbitrary text,
// and the placeholder expansion of the commands it accepted.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "rgbd/launcher/pipeline_config.hpp"

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const fs::path file = fs::temp_directory_path() / ("rgbd-fuzz-pipeline-" + std::to_string(getpid()) + ".yaml");
  std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<long>(size));
  try {
    const rgbd::launcher::PipelineConfig config = rgbd::launcher::loadPipelineConfig(file.string());
    for (const auto& m : config.modules) rgbd::launcher::expandCommand(m.command, config, "/cfg", "/bin");
  } catch (const std::runtime_error&) {
    // "FILE: reason naming the key": the documented outcome for a bad pipeline file.
  }
  return 0;
}
