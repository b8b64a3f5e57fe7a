#include <map>

#include "rgbd/capture/options.hpp"
#include "rgbd/capture/sources.hpp"

namespace rgbd::capture {

void addSourceOptions(CLI::App& app, SourceOptions& o, const std::string& default_uri) {
  o.uri = default_uri;
  std::string schemes;
  for (const std::string& s : sourceSchemes()) schemes += (schemes.empty() ? "" : ", ") + s + ":";
  app.add_option("--source,-s", o.uri, "Where frames come from (" + schemes + " or a path: .oni, .pcd, TUM folder)")
      ->capture_default_str();
  app.add_flag("--loop", o.loop, "File sources: start over at the end");
  app.add_option("--realtime", o.realtime, ".oni: play at the recorded speed (false: every frame, as fast as read)")
      ->capture_default_str();
  app.add_option("--fx", o.given.fx, "Focal length u, pixels; given intrinsics override the source's (0 = the source's own)")
      ->capture_default_str();
  app.add_option("--fy", o.given.fy, "Focal length v, pixels (0 = fx)")->capture_default_str();
  app.add_option("--cx", o.given.cx, "Principal point u, pixels (-1 = grid centre)")->capture_default_str();
  app.add_option("--cy", o.given.cy, "Principal point v, pixels (-1 = grid centre)")->capture_default_str();
  app.add_option("--width", o.camera.width, "Pixel grid the intrinsics are for (scaled to the sensor's grid)")
      ->capture_default_str();
  app.add_option("--height", o.camera.height, "Pixel grid height the intrinsics are for")->capture_default_str();
  app.add_option("--depth-scale", o.depth_units_per_metre,
                 "Image pairs: depth value per metre (1000 = mm, TUM PNG 5000)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--rate", o.rate_hz, "Sources without timestamps: capture rate their times are spaced by, Hz")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--timeout-ms", o.timeout_ms, "Live sources: no frame for this long = device lost")
      ->capture_default_str()
      ->check(CLI::Range(50, 600000));
}

void finishSourceOptions(const CLI::App&, SourceOptions& o) {
  // Without given intrinsics, sources that carry none use fx=fy=525 at the grid's centre.
  o.camera_given = o.given.fx > 0;
  if (o.camera_given) {
    o.camera.fx = o.given.fx;
    o.camera.fy = o.given.fy > 0 ? o.given.fy : o.given.fx;
  }
  o.camera.cx = o.given.cx >= 0 ? o.given.cx : (o.camera.width - 1) / 2.0;
  o.camera.cy = o.given.cy >= 0 ? o.given.cy : (o.camera.height - 1) / 2.0;
  if (!o.camera.problem().empty()) throw SourceError("intrinsics: " + o.camera.problem());
}

void addEncodingOptions(CLI::App& app, FrameEncoding& e) {
  static const std::map<std::string, ColorEncoding> kColor = {{"raw", ColorEncoding::kRaw}, {"jpeg", ColorEncoding::kJpeg}};
  static const std::map<std::string, DepthEncoding> kDepth = {{"raw", DepthEncoding::kRaw}, {"zlib", DepthEncoding::kZlib},
                                                                {"zstd", DepthEncoding::kZstd}};
  app.add_option("--color-encoding", e.color, "Colour in the message: raw (RGB8) or jpeg")
      ->transform(CLI::CheckedTransformer(kColor, CLI::ignore_case))
      ->default_str("jpeg");
  app.add_option("--jpeg-quality", e.jpeg_quality, "JPEG quality 1..100")->capture_default_str()->check(CLI::Range(1, 100));
  app.add_option("--depth-encoding", e.depth, "Depth in the message: raw (uint16 mm), zlib or zstd (2-3x faster)")
      ->transform(CLI::CheckedTransformer(kDepth, CLI::ignore_case))
      ->default_str("zstd");
  app.add_option("--zlib-level", e.zlib_level, "zlib level 0..9")->capture_default_str()->check(CLI::Range(0, 9));
  app.add_option("--zstd-level", e.zstd_level, "zstd level 1..19")->capture_default_str()->check(CLI::Range(1, 19));
}

}  // namespace rgbd::capture
