#include "rgbd/hog_detector/options.hpp"

#include "rgbd/config.hpp"

#include <cstdlib>
#include <filesystem>

#include <CLI/CLI.hpp>
#include <stdexcept>

namespace rgbd {

DetectorParams DetectorOptions::resolve() const {
  DetectorParams p = params;
  p.methods.clear();
  for (const std::string& m : methods) p.methods.push_back(parseMethod(m));
  p.whitened_terms = whitened_terms == "auto" ? whitened::kAutoTerms : whitened::parseTerms(whitened_terms);
  if (hog_weighting == "opencv")
    p.hog.weighting = hog::Weighting::kOpenCv;
  else if (hog_weighting == "cell-shared")
    p.hog.weighting = hog::Weighting::kCellShared;
  else
    throw std::invalid_argument("--hog-weighting must be opencv or cell-shared, not '" + hog_weighting + "'");
  if (small_segment == "centre")
    p.small_segment = SmallSegment::kCentre;
  else if (small_segment == "skip")
    p.small_segment = SmallSegment::kSkip;
  else
    throw std::invalid_argument("--small-segment must be centre or skip, not '" + small_segment + "'");
  return p;
}

std::string defaultPrototypePath() {
  if (const char* env = std::getenv("RGBD_DEFAULT_PROTOTYPE"); env && *env) return env;
  return dataFilePath(RGBD_DEFAULT_PROTOTYPE);
}

std::vector<Prototype> DetectorOptions::loadPrototypes() const {
  std::vector<std::string> paths = prototypes;
  if (paths.empty()) {
    // The project ships no photos: its default prototype is a bag of its own generated
    // scenes, which the build renders (rgbd-synth --prototype-out).
    const std::string fallback = defaultPrototypePath();
    if (!std::filesystem::exists(fallback))
      throw std::runtime_error("no prototype image: pass --prototype PATH (a photo of the object; repeatable), or "
                               "build the default one (" + fallback + ", made by rgbd-synth --prototype-out)");
    paths.push_back(fallback);
  }
  std::vector<Prototype> out;
  for (const std::string& path : paths) out.push_back(loadPrototype(path));
  return out;
}

void addDetectorOptions(CLI::App& app, DetectorOptions& o) {
  app.add_option("--prototype", o.prototypes,
                 "Prototype image of the object (repeatable; PNG alpha = mask); default: the bag the build renders "
                 "from the generated scenes (build/share/rgbd/prototype_backpack.png)")
      ->type_name("PATH");
  app.add_option("--methods", o.methods,
                 "Methods to run: whitened-hog (not in the report: learned model, see --model) and the report's "
                 "image-only, multi-scale, single-scale, target-scaling (the first one decides the frame's best detection)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--hog-weighting", o.hog_weighting,
                 "opencv (as cv::HOGDescriptor: in-block Gaussian + bilinear split) or cell-shared (faster)")
      ->capture_default_str();
  DetectorParams& p = o.params;
  app.add_option("--prototype-max-side", p.prototype_max_side,
                 "Prototypes are resized so their longer side has this many pixels (0 = as given)")
      ->capture_default_str();
  app.add_option("--min-scale", p.min_scale, "Multi-scale: smallest prototype scale")->capture_default_str();
  app.add_option("--max-scale", p.max_scale, "Multi-scale: largest prototype scale")->capture_default_str();
  app.add_option("--scale-step", p.scale_step, "Multi-scale: scale increment")->capture_default_str();
  app.add_flag("--size-prior,!--no-size-prior", p.size_prior,
               "Weight segment scores by a Gaussian of the segment radius")
      ->capture_default_str();
  app.add_option("--size-prior-mean", p.size_prior_mean_m, "Size prior: mean segment radius, metres")
      ->capture_default_str();
  app.add_option("--size-prior-sd", p.size_prior_sd_m, "Size prior: standard deviation, metres")
      ->capture_default_str();
  app.add_option("--min-segment-side", p.min_segment_side_px, "Segments with a thinner box (pixels) are skipped")
      ->capture_default_str();
  app.add_option("--small-segment", o.small_segment,
                 "A segment box smaller than the window: centre (one window centred on it) or skip (not scored)")
      ->capture_default_str();
  app.add_option("--nms-iou", p.nms_iou, "Non-maximum suppression: overlap (IoU) above which the weaker goes")
      ->capture_default_str();
  app.add_option("--max-detections", p.max_detections_per_method, "Hypotheses kept per method after NMS")
      ->capture_default_str();
  app.add_option("--model", p.whitened_model,
                 "whitened-hog: model file written by rgbd-train-detector (default: the one the build trains from "
                 "the generated scenes, build/share/rgbd/whitened_hog_model.json)")
      ->type_name("FILE");
  app.add_option("--whitened-terms", o.whitened_terms,
                 "whitened-hog: terms that score, any of hog,shape,colour,net-scores,net-embedding (each subset has "
                 "its own learned weights and threshold in the model; for ablation), or auto: the model's default "
                 "terms (with the network's when the model has them)")
      ->capture_default_str();
  app.add_option("--whitened-threshold", p.whitened_threshold,
                 "whitened-hog: report hypotheses whose probability is at least this (< 0 = the model's learned "
                 "threshold; 0 = every segment)")
      ->capture_default_str();
  app.add_option("--whitened-min-side", p.whitened_min_side_px,
                 "whitened-hog: segment boxes thinner than this many pixels are not scored")
      ->capture_default_str();
}

}  // namespace rgbd
