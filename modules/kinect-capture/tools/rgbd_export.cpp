// rgbd-export: writes the frame_t events of an LCM log back out as a sequence
// folder in the TUM layout (rgb/, depth/, rgb.txt, depth.txt, camera.yaml).
#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "rgbd/compression.hpp"
#include "rgbd/config.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/lcm_node.hpp"
#include "rgbd/message_validation.hpp"
#include "rgbd/sequence_folder.hpp"

using namespace rgbd;

int main(int argc, char** argv) {
  CLI::App app{"rgbd-export: writes the frames of an LCM log as a TUM-layout sequence folder"};
  std::string input, output, channel = kFrameChannel;
  double depth_scale = 5000.0;
  int64_t max_frames = 0;
  app.add_option("--input,-i", input, "LCM log file to read")->required();
  app.add_option("--output,-o", output, "Sequence folder to create")->required();
  app.add_option("--channel", channel, "Channel of the frames")->capture_default_str();
  app.add_option("--depth-scale", depth_scale, "Depth PNG value per metre (TUM: 5000; 1000 keeps mm exactly)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--max-frames", max_frames, "Stop after this many frames (0 = all)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  if (const int code = parseCommandLine(app, argc, argv); code >= 0) return code;

  try {
    if (!std::filesystem::is_regular_file(input)) throw std::runtime_error("log '" + input + "' does not exist");
    lcm::LogFile log(input, "r");
    if (!log.good()) throw std::runtime_error("cannot read log '" + input + "'");
    std::unique_ptr<SequenceWriter> writer;
    int64_t n = 0, rejected = 0, events = 0;
    std::string first_reason;
    while (const lcm::LogEvent* ev = log.readNextEvent()) {
      ++events;
      if (ev->channel != channel) continue;
      frame_t msg;
      const std::string reason = decodeAndValidate(ev->data, ev->datalen, msg);
      RgbdFrame frame;
      try {
        if (!reason.empty()) throw CodecError(reason);
        frame = decodeFrame(msg);
      } catch (const CodecError& e) {
        if (first_reason.empty()) first_reason = "event " + std::to_string(ev->eventnum) + ": " + e.what();
        ++rejected;
        continue;
      }
      if (!writer) writer = std::make_unique<SequenceWriter>(output, frame.camera, depth_scale);
      writer->write(frame, frame.utime / 1e6);
      if (++n == max_frames) break;
    }
    if (writer) writer->close();
    if (n == 0)
      throw std::runtime_error("no valid frame on channel " + channel + " in '" + input + "' (" + std::to_string(events) +
                               " events" + (first_reason.empty() ? "" : "; " + first_reason) + ")");
    std::printf("rgbd-export: %lld frames -> %s%s\n", static_cast<long long>(n), output.c_str(),
                rejected ? (" (" + std::to_string(rejected) + " malformed frames skipped; first: " + first_reason + ")").c_str() : "");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rgbd-export: %s\n", e.what());
    return 1;
  }
}
