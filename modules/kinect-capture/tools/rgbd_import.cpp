// rgbd-import: reads any capture source (dataset, recording, sensor) and writes
// its frames as rgbd::frame_t events into an LCM log file, the event times being
// the frames' capture times, so a dataset can be replayed with lcm-logplayer
// or read directly with file://LOG?speed=0.
#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <filesystem>

#include "rgbd/capture/options.hpp"
#include "rgbd/capture/sources.hpp"
#include "rgbd/compression.hpp"
#include "rgbd/config.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/lcm_node.hpp"

using namespace rgbd;
using namespace rgbd::capture;

int main(int argc, char** argv) {
  CLI::App app{"rgbd-import: writes the frames of a source into an LCM log (frame_t events at their capture times)"};
  SourceOptions source_options;
  addSourceOptions(app, source_options, "");
  source_options.realtime = false;  // recordings: every frame, as fast as they decode
  FrameEncoding encoding;
  encoding.color = ColorEncoding::kRaw;  // lossless by default: a log is an archive
  addEncodingOptions(app, encoding);
  app.get_option("--color-encoding")->default_str("raw");
  std::string output, channel = kFrameChannel;
  int64_t max_frames = 0;
  app.add_option("--output,-o", output, "LCM log file to write")->required();
  app.add_option("--channel", channel, "Channel of the events")->capture_default_str();
  app.add_option("--max-frames", max_frames, "Stop after this many frames (0 = all; needed for live sources)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.get_option("--source")->required();
  if (const int code = parseCommandLine(app, argc, argv); code >= 0) return code;

  try {
    finishSourceOptions(app, source_options);
    if (source_options.loop) throw SourceError("--loop makes no sense for an import (it would never end)");
    auto source = openSource(source_options);
    if (source->live() && max_frames == 0) throw SourceError(source->name() + " is live: give --max-frames");
    const std::filesystem::path out_path(output);
    if (out_path.has_parent_path() && !std::filesystem::is_directory(out_path.parent_path()))
      throw SourceError("output folder '" + out_path.parent_path().string() + "' does not exist");
    lcm::LogFile log(output, "w");
    if (!log.good()) throw SourceError("cannot write '" + output + "'");
    int64_t n = 0, bytes = 0, last_utime = INT64_MIN;
    RgbdFrame frame;
    while ((max_frames == 0 || n < max_frames) && source->next(frame)) {
      frame.seq = n;
      frame_t msg = encodeFrame(frame, encoding);
      std::vector<uint8_t> buf(msg.getEncodedSize());
      msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
      lcm::LogEvent ev;
      ev.eventnum = n;
      // Log readers expect non-decreasing event times.
      ev.timestamp = std::max(frame.utime, last_utime);
      last_utime = ev.timestamp;
      ev.channel = channel;
      ev.datalen = static_cast<int32_t>(buf.size());
      ev.data = buf.data();
      if (log.writeEvent(&ev) != 0) throw SourceError("writing '" + output + "' failed (disk full?)");
      bytes += static_cast<int64_t>(buf.size());
      ++n;
    }
    if (n == 0) throw SourceError(source->name() + " gave no frame");
    std::printf("rgbd-import: %lld frames from %s -> %s (%s, %.0f bytes/frame)\n", static_cast<long long>(n),
                source->name().c_str(), output.c_str(), channel.c_str(), static_cast<double>(bytes) / n);
    return 0;
  } catch (const SourceError& e) {
    std::fprintf(stderr, "rgbd-import: %s\n", e.what());
  } catch (const CodecError& e) {
    std::fprintf(stderr, "rgbd-import: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rgbd-import: %s\n", e.what());
  }
  return 1;
}
