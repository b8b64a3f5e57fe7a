// rgbd-oni: records an OpenNI2 device to an .oni file, and makes recordings that
// OpenNI 2.2 cannot play (no xnCropping property, e.g. from DummyDevice) playable.
#include <cstdio>

#include "rgbd/capture/sources.hpp"
#include "rgbd/config.hpp"

using namespace rgbd::capture;

int main(int argc, char** argv) {
  CLI::App app{"rgbd-oni: record OpenNI2 devices to .oni files; check and fix recordings for OpenNI 2.2's player"};
  app.require_subcommand(1);
  std::string uri = "Dummy", path;
  int frames = 300;
  auto* record = app.add_subcommand("record", "Record depth and colour of a device (lossless) and make the file playable");
  record->add_option("--device", uri, "OpenNI2 device URI (\"\" = first device)")->capture_default_str();
  record->add_option("--frames", frames, "Depth frames to record (at least)")->capture_default_str()->check(CLI::Range(1, 1000000));
  record->add_option("file", path, ".oni file to write")->required();
  auto* check = app.add_subcommand("check", "Exit 0 when every node of the recording has xnCropping (else 3)");
  check->add_option("file", path, ".oni file")->required()->check(CLI::ExistingFile);
  auto* fix = app.add_subcommand("fix", "Add xnCropping (cropping off) to every node lacking it, in place");
  fix->add_option("file", path, ".oni file")->required()->check(CLI::ExistingFile);
  if (const int code = rgbd::parseCommandLine(app, argc, argv); code >= 0) return code;
  try {
    if (*record) {
      recordOpenNI2(uri, path, frames);
      std::printf("rgbd-oni: recorded %d+ frames of '%s' to %s\n", frames, uri.c_str(), path.c_str());
    } else if (*check) {
      const bool ok = oniHasCropping(path);
      std::printf("rgbd-oni: %s %s\n", path.c_str(), ok ? "is playable" : "lacks xnCropping: OpenNI 2.2 plays no frame (run: rgbd-oni fix)");
      return ok ? 0 : 3;
    } else if (*fix) {
      const int n = addOniCropping(path);
      std::printf("rgbd-oni: %s: added xnCropping to %d node(s)\n", path.c_str(), n);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rgbd-oni: %s\n", e.what());
    return 1;
  }
}
