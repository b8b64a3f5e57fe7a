// The TUM folder reader (rgb.txt, depth.txt, camera.yaml, labels.csv) on
// arbitrary text: the input is split at 0x00 bytes into the four files.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "rgbd/sequence_folder.hpp"

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const fs::path dir = fs::temp_directory_path() / ("rgbd-fuzz-seq-" + std::to_string(getpid()));
  static bool made = [] {
    fs::create_directories(dir / "rgb");
    fs::create_directories(dir / "depth");
    std::ofstream(dir / "rgb" / "1.png") << "not a png";
    std::ofstream(dir / "depth" / "1.png") << "not a png";
    return true;
  }();
  (void)made;
  const char* names[] = {"rgb.txt", "depth.txt", "camera.yaml", "labels.csv"};
  size_t start = 0;
  for (int i = 0; i < 4; ++i) {
    size_t end = start;
    while (end < size && data[end] != 0) ++end;
    std::ofstream(dir / names[i], std::ios::binary)
        .write(reinterpret_cast<const char*>(data + std::min(start, size)), static_cast<long>(end - std::min(start, end)));
    start = end + 1;
  }
  try {
    const rgbd::SequenceFolder seq = rgbd::SequenceFolder::open(dir.string());
    for (size_t i = 0; i < seq.size() && i < 4; ++i) {
      try {
        seq.load(i);
      } catch (const std::runtime_error&) {
      }
    }
  } catch (const std::runtime_error&) {
    // A one-line reason: the documented outcome for a bad folder.
  }
  return 0;
}
