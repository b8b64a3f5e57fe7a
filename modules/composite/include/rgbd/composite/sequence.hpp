#pragma once
// One background written as a TUM sequence folder of composites: the frames with a pasted
// object (labels.csv: its visible box), then bare frames (no label), and composites.csv with
// what was drawn. rgbd-composite writes one per background of its split; rgbd-teach one per
// background of the user's object.
#include <optional>
#include <string>
#include <vector>

#include "rgbd/composite/cutout.hpp"
#include "rgbd/composite/paste.hpp"
#include "rgbd/composite/split.hpp"
#include "rgbd/frame_codec.hpp"

namespace rgbd::composite {

struct SequenceOptions {
  int composites = 6;     ///< frames with the object (attempted; a refused placement is skipped)
  int negatives = 1;      ///< bare real frames after them
  uint64_t seed = 1;      ///< the same seed, frames and cut-outs give the same bytes
  std::string label = "backpack";  ///< the label's name in labels.csv
  CompositeOptions composite;
};

struct SequenceResult {
  int positives = 0, negatives = 0;
  std::vector<std::string> refusals;  ///< one line per refused composite ("frame k (instance): reason")
  std::string no_plane;               ///< why the first frame has no support plane ("" = it has one)
  double tilt_deg = 0;                ///< the first frame's plane tilt
  double cpu_s = 0;                   ///< compositing CPU time
  std::optional<Composite> first;     ///< the first composite, for a contact sheet
};

/// Every frame of a background (its uri, through rgbd::capture::openSource). Throws
/// std::runtime_error naming the background when it cannot be read or has no frame.
std::vector<RgbdFrame> readBackgroundFrames(const Background& background);

/// A background from a path of the user's: a .pcd (organized cloud), a folder of *_rgb / *_depth
/// pairs, or "COLOR,DEPTH" (an image pair; .ppm: the NYU raw frame). Named after its stem.
Background backgroundFromPath(const std::string& path, double depth_units_per_metre = 1000);

/// Writes out_dir/<name>/: the frames take the cut-outs in a seeded shuffled order (each frame a
/// different one while there are enough), each pasted on its frame's fitted support plane.
/// A frame without a plane ends the composites (the bare frames are still written).
SequenceResult writeCompositeSequence(const std::string& out_dir, const std::string& name,
                                      const std::vector<RgbdFrame>& frames, const std::vector<BackpackCutout>& cutouts,
                                      const SequenceOptions& options);

}  // namespace rgbd::composite
