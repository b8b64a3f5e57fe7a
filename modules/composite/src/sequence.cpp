#include "rgbd/composite/sequence.hpp"

#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "rgbd/capture/frame_source.hpp"
#include "rgbd/composite/random.hpp"
#include "rgbd/sequence_folder.hpp"

namespace rgbd::composite {

namespace fs = std::filesystem;

namespace {

constexpr const char* kCsvHeader =
    "timestamp,background_frame,instance,pose,distance_m,height_m,thickness_m,flip,gain,visible_fraction,box_x,box_y,"
    "tries\n";

std::string csvRow(double t, int bg_frame, const Placement* p) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(6) << t << "," << bg_frame << "," << std::setprecision(3);
  if (!p) return s.str() + "-,none,,,,,,,,,\n";
  s << p->instance << "," << (p->pose.lying ? "lying" : "standing") << "," << p->distance_m << ","
    << p->pose.height_m << "," << p->pose.thickness_m << "," << (p->pose.flip ? 1 : 0) << "," << p->gain << ","
    << p->visible_fraction << "," << p->box.x << "," << p->box.y << "," << p->tries << "\n";
  return s.str();
}

// A seeded shuffle of the cut-outs' indices, so that each frame of a sequence shows another one.
std::vector<size_t> cutoutOrder(size_t n, uint64_t seed) {
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  Rng shuffle(seed);
  for (size_t i = n; i > 1; --i) std::swap(order[i - 1], order[static_cast<size_t>(shuffle.index(int(i)))]);
  return order;
}

// A frame resized by s (colour by area, depth by nearest: no depth between surfaces), its
// intrinsics with it (pixel centres stay centres).
RgbdFrame scaled(const RgbdFrame& f, double s) {
  RgbdFrame out = f;
  const cv::Size size(static_cast<int>(std::lround(f.color.cols * s)), static_cast<int>(std::lround(f.color.rows * s)));
  cv::resize(f.color, out.color, size, 0, 0, cv::INTER_AREA);
  cv::resize(f.depth, out.depth, size, 0, 0, cv::INTER_NEAREST);
  out.camera.fx = f.camera.fx * s;
  out.camera.fy = f.camera.fy * s;
  out.camera.cx = (f.camera.cx + 0.5) * s - 0.5;
  out.camera.cy = (f.camera.cy + 0.5) * s - 0.5;
  out.camera.width = size.width;
  out.camera.height = size.height;
  return out;
}

}  // namespace

std::vector<RgbdFrame> readBackgroundFrames(const Background& b) {
  capture::SourceOptions so;
  so.uri = b.uri;
  so.depth_units_per_metre = b.depth_units_per_metre;
  so.realtime = false;
  if (b.camera) {
    so.camera = *b.camera;
    so.camera_given = true;
  }
  std::vector<RgbdFrame> frames;
  try {
    auto source = capture::openSource(so);
    RgbdFrame f;
    while (source->next(f)) frames.push_back(b.scale < 1 ? scaled(f, b.scale) : f);
  } catch (const std::exception& e) {
    throw std::runtime_error("background " + b.name + ": " + e.what());
  }
  if (frames.empty()) throw std::runtime_error("background " + b.name + " (" + b.uri + "): no frames");
  return frames;
}

Background backgroundFromPath(const std::string& path, double depth_units_per_metre) {
  Background b;
  b.path = path;
  b.depth_units_per_metre = depth_units_per_metre;
  const size_t comma = path.find(',');
  const fs::path first = fs::absolute(path.substr(0, comma));
  b.name = first.stem().string();
  if (comma != std::string::npos) {
    const std::string second = fs::absolute(path.substr(comma + 1)).string();
    b.uri = (first.extension() == ".ppm" ? "nyu:" : "pair:") + first.string() + "," + second;
  } else {
    b.uri = (first.extension() == ".pcd" ? "pcd:" : "pairs:") + first.string();
  }
  return b;
}

SequenceResult writeCompositeSequence(const std::string& out_dir, const std::string& name,
                                      const std::vector<RgbdFrame>& frames, const std::vector<BackpackCutout>& cutouts,
                                      const SequenceOptions& options) {
  if (frames.empty()) throw std::invalid_argument("writeCompositeSequence: " + name + " has no frames");
  if (cutouts.empty()) throw std::invalid_argument("writeCompositeSequence: no cut-outs");
  SequenceResult r;
  // First pass: each frame's support plane.
  std::vector<std::optional<SupportPlane>> planes;
  for (size_t i = 0; i < frames.size(); ++i) {
    PlaneFitOptions po;
    po.seed = seedFor(options.seed, name + "/plane", i);
    std::string why;
    planes.push_back(fitSupportPlane(frames[i].depth, frames[i].camera, po, &why));
    if (i == 0) r.no_plane = planes.back() ? "" : why;
  }
  if (planes.front()) r.tilt_deg = planes.front()->tilt_deg;
  const std::vector<size_t> order = cutoutOrder(cutouts.size(), seedFor(options.seed, name + "/order", 0));

  // Second pass: the composites, then the bare frames.
  SequenceWriter writer((fs::path(out_dir) / name).string(), frames.front().camera);
  std::ofstream csv(fs::path(out_dir) / name / "composites.csv");
  csv << kCsvHeader;
  int idx = 0;
  for (int k = 0; k < options.composites; ++k) {
    const int fi = k % static_cast<int>(frames.size());
    if (!planes[static_cast<size_t>(fi)]) break;
    const BackpackCutout& cut = cutouts[order[static_cast<size_t>(k) % order.size()]];
    const std::clock_t c0 = std::clock();
    std::string why;
    auto c = compositeBackpack(frames[fi], *planes[static_cast<size_t>(fi)], cut, options.composite,
                               seedFor(options.seed, name, static_cast<uint64_t>(k)), &why);
    r.cpu_s += double(std::clock() - c0) / CLOCKS_PER_SEC;
    if (!c) {
      r.refusals.push_back("frame " + std::to_string(k) + " (" + cut.name + "): " + why);
      continue;
    }
    const double t = 1.0 + idx++ / 30.0;
    writer.write(c->frame, t, {{c->placement.box, options.label}});
    csv << csvRow(t, fi, &c->placement);
    if (!r.first) r.first = std::move(*c);
    ++r.positives;
  }
  for (int k = 0; k < options.negatives; ++k) {
    const int fi = k % static_cast<int>(frames.size());
    const double t = 1.0 + idx++ / 30.0;
    writer.write(frames[fi], t, {});
    csv << csvRow(t, fi, nullptr);
    ++r.negatives;
  }
  writer.close();
  return r;
}

}  // namespace rgbd::composite
