#pragma once
// Command-line options shared by kinect-capture and rgbd-import.
#include <CLI/CLI.hpp>

#include "rgbd/capture/frame_source.hpp"
#include "rgbd/frame_codec.hpp"

namespace rgbd::capture {

/// --source, --loop, --realtime, --fx/--fy/--cx/--cy/--width/--height, --depth-scale, --rate, --timeout-ms.
/// Call finishSourceOptions() after parsing.
void addSourceOptions(CLI::App& app, SourceOptions& options, const std::string& default_uri);
/// Marks the camera as given when --fx was set and checks it; throws SourceError.
void finishSourceOptions(const CLI::App& app, SourceOptions& options);

/// --color-encoding raw|jpeg, --jpeg-quality 1..100, --depth-encoding raw|zlib, --zlib-level 0..9.
void addEncodingOptions(CLI::App& app, FrameEncoding& encoding);

}  // namespace rgbd::capture
