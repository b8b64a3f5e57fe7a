// rgbd-teach: a whitened-hog model of the user's own object from its photos. The photos (with
// masks, or cut out by GrabCut) are pasted into real RGB-D frames as rgbd-composite does; the
// trainer (rgbd/training/trainer.hpp) learns templates from the photos and composites, and its terms,
// weights and threshold from other composites and the bare frames; then the model is checked on
// composites in backgrounds it never saw (every check_every-th background, held out by frame).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <unistd.h>

#include "rgbd/composite/sequence.hpp"
#include "rgbd/config.hpp"
#include "rgbd/dnn_detector/options.hpp"
#include "rgbd/training/evaluate.hpp"
#include "rgbd/training/sources.hpp"
#include "rgbd/training/trainer.hpp"

namespace fs = std::filesystem;
namespace c = rgbd::composite;
namespace t = rgbd::training;

namespace {

struct Config {
  std::string name, out, work, split_config = rgbd::configDir() + "/composite.yaml", data_dir;
  std::vector<std::string> photos, masks, backgrounds;
  int composites = 6, negatives = 2, check_every = 4;
  double min_height_m = 0.35, max_height_m = 0.55;
  uint64_t seed = 1;
  double fp_weight = 2;
  rgbd::FrameSegmenterOptions segmenter;
};

/// Elapsed wall time since the start, for the progress lines.
class Clock {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

void step(const Clock& clock, int k, const std::string& what) {
  std::printf("[%d/5 %6.1f s] %s\n", k, clock.seconds(), what.c_str());
  std::fflush(stdout);
}

// The object's pixels of a photo without a mask: GrabCut from a rectangle 5% inside the border
// (the object is taken to fill the photo's middle), then its largest connected part.
cv::Mat grabCutMask(const cv::Mat& bgr) {
  const int mx = std::max(1, bgr.cols / 20), my = std::max(1, bgr.rows / 20);
  const cv::Rect rect(mx, my, bgr.cols - 2 * mx, bgr.rows - 2 * my);
  cv::Mat gc(bgr.size(), CV_8UC1, cv::Scalar(cv::GC_BGD)), bg_model, fg_model;
  cv::grabCut(bgr, gc, rect, bg_model, fg_model, 5, cv::GC_INIT_WITH_RECT);
  cv::Mat fg = (gc == cv::GC_FGD) | (gc == cv::GC_PR_FGD);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(fg, labels, stats, centroids, 8);
  int best = 0;
  for (int i = 1; i < n; ++i)
    if (!best || stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = i;
  return best ? cv::Mat(labels == best) : fg;
}

/// First step: one cut-out per photo; each mask used (or made) is written to work/masks/ and goes
/// with its photo to the trainer as a positive.
std::vector<c::BackpackCutout> cutOuts(const Config& cfg, std::vector<t::PhotoBox>& boxes) {
  std::vector<c::BackpackCutout> cuts;
  fs::create_directories(fs::path(cfg.work) / "masks");
  for (size_t i = 0; i < cfg.photos.size(); ++i) {
    const std::string& photo = cfg.photos[i];
    const cv::Mat bgr = cv::imread(photo, cv::IMREAD_COLOR);
    if (bgr.empty()) throw std::runtime_error("photo " + photo + ": cannot be read as an image");
    cv::Mat mask;
    if (i < cfg.masks.size()) {
      mask = cv::imread(cfg.masks[i], cv::IMREAD_GRAYSCALE);
      if (mask.empty()) throw std::runtime_error("mask " + cfg.masks[i] + ": cannot be read as an image");
      if (mask.size() != bgr.size())
        throw std::runtime_error("mask " + cfg.masks[i] + " is " + std::to_string(mask.cols) + "x" +
                                 std::to_string(mask.rows) + ", its photo " + photo + " " + std::to_string(bgr.cols) +
                                 "x" + std::to_string(bgr.rows));
      mask = mask > 127;
    } else {
      mask = grabCutMask(bgr);
    }
    const cv::Rect box = cv::boundingRect(mask);
    const double fraction = double(cv::countNonZero(mask)) / mask.total();
    if (box.width < 16 || box.height < 16 || fraction < 0.02)
      throw std::runtime_error("photo " + photo + ": the object's mask is " + std::to_string(box.width) + "x" +
                               std::to_string(box.height) + " px (" + std::to_string(int(100 * fraction)) +
                               "% of the photo); give a --mask or a photo the object fills");
    const std::string stem = fs::path(photo).stem().string();
    const std::string mask_path = (fs::path(cfg.work) / "masks" / (stem + ".png")).string();
    cv::imwrite(mask_path, mask);
    c::BackpackCutout cut;
    cut.name = cut.photo = stem;
    cv::cvtColor(bgr(box), cut.rgb, cv::COLOR_BGR2RGB);
    cut.mask = mask(box).clone();
    cuts.push_back(cut);
    boxes.push_back({fs::absolute(photo).string(), mask_path, box, {}});  // (no photo tag: teach does not cross-fit)
    std::printf("    %s: %s %dx%d px (%.0f%% of the photo), mask %s\n", stem.c_str(),
                i < cfg.masks.size() ? "masked" : "cut out by GrabCut", box.width, box.height, 100 * fraction,
                mask_path.c_str());
  }
  return cuts;
}

std::vector<c::Background> backgroundsOf(const Config& cfg) {
  if (cfg.backgrounds.empty()) return c::loadSplitConfig(cfg.split_config, cfg.data_dir).train;
  std::vector<c::Background> out;
  for (const std::string& p : cfg.backgrounds) out.push_back(c::backgroundFromPath(p));
  return out;
}

struct Folders {
  std::vector<std::string> templates, calib, check;
};

/// Second step: per background, composites for the templates and for the calibration (other
/// seeds) or, for every check_every-th background, for the check.
Folders writeComposites(const Config& cfg, const std::vector<c::Background>& backgrounds,
                        const std::vector<c::BackpackCutout>& cuts) {
  Folders f;
  c::SequenceOptions so;
  so.composites = cfg.composites;
  so.negatives = cfg.negatives;
  so.label = cfg.name;
  so.composite.min_height_m = cfg.min_height_m;
  so.composite.max_height_m = cfg.max_height_m;
  int done = 0, positives = 0, refused = 0;
  const bool tty = isatty(fileno(stdout));
  for (size_t i = 0; i < backgrounds.size(); ++i) {
    const c::Background& b = backgrounds[i];
    const std::vector<rgbd::RgbdFrame> frames = c::readBackgroundFrames(b);
    const bool check = cfg.check_every > 0 && i % static_cast<size_t>(cfg.check_every) ==
                                                  static_cast<size_t>(cfg.check_every) - 1;
    auto write = [&](const char* part, uint64_t seed, std::vector<std::string>& into) {
      so.seed = seed;
      const std::string dir = (fs::path(cfg.work) / part).string();
      const c::SequenceResult r = c::writeCompositeSequence(dir, b.name, frames, cuts, so);
      positives += r.positives;
      refused += static_cast<int>(r.refusals.size());
      into.push_back((fs::path(dir) / b.name).string());
    };
    if (check) {
      write("check", cfg.seed + 2000, f.check);
    } else {
      write("templates", cfg.seed, f.templates);
      write("calib", cfg.seed + 1000, f.calib);
    }
    // On a terminal one line that counts up; in a log one line per background.
    std::printf("%s    %d/%zu backgrounds, %d composites, %d refused", tty ? "\r" : "", ++done, backgrounds.size(),
                positives, refused);
    if (!tty) std::printf(" (%s)\n", b.name.c_str());
    std::fflush(stdout);
  }
  if (tty) std::printf("\n");
  if (f.calib.empty()) throw std::runtime_error("no background left for calibration: give more --background");
  return f;
}

int teach(const Config& cfg) {
  const Clock clock;
  step(clock, 1, "cut-outs of " + cfg.name + " from " + std::to_string(cfg.photos.size()) + " photo(s)");
  std::vector<t::PhotoBox> boxes;
  const std::vector<c::BackpackCutout> cuts = cutOuts(cfg, boxes);

  const std::vector<c::Background> backgrounds = backgroundsOf(cfg);
  step(clock, 2, "composites in " + std::to_string(backgrounds.size()) + " real background(s), every " +
                     std::to_string(cfg.check_every) + "th held out for the check, in " + cfg.work);
  const Folders folders = writeComposites(cfg, backgrounds, cuts);

  step(clock, 3, "templates and background statistics (" + std::to_string(folders.templates.size()) + " sequences)");
  t::TrainerOptions options;
  options.clusters = 0;  // no generated scenes: their bags are not this object
  options.objective.fp_weight = cfg.fp_weight;
  // The network's evidence, as dnn-detector makes it, when the network is there: its embedding
  // learns this object from the composites (its backpack score does not know it).
  std::unique_ptr<rgbd::dnn::EvidenceExtractor> evidence;
  if (const rgbd::dnn::EvidenceParams p = rgbd::loadEvidenceParams();
      std::filesystem::exists(p.network.empty() ? rgbd::dnn::defaultNetworkPath() : p.network)) {
    evidence = std::make_unique<rgbd::dnn::EvidenceExtractor>(p);
    options.network_features = evidence->features();
  }
  t::Trainer trainer(options);
  t::addPhotoPositives(trainer, boxes);
  for (const std::string& seq : folders.templates) t::addFolderTemplateFrames(trainer, seq, true);
  trainer.buildTemplates();

  step(clock, 4, "terms, weights and threshold (" + std::to_string(folders.calib.size()) + " sequences)");
  rgbd::FrameSegmenter segmenter(cfg.segmenter.load());
  for (const std::string& seq : folders.calib) t::addFolderCalibrationFrames(trainer, segmenter, seq, evidence.get());
  nlohmann::json record = {{"tool", "rgbd-teach"},       {"object", cfg.name},
                           {"photos", cfg.photos},       {"masks", cfg.masks},
                           {"seed", cfg.seed},           {"composites_per_background", cfg.composites},
                           {"check_every", cfg.check_every}, {"height_m", {cfg.min_height_m, cfg.max_height_m}}};
  const rgbd::whitened::Model model = trainer.finish(record);
  model.save(cfg.out);

  if (folders.check.empty()) {
    step(clock, 5, "no check: no background held out (--check-every 0)");
  } else {
    step(clock, 5, "check on " + std::to_string(folders.check.size()) + " held-out background(s)");
    t::EvaluationOptions eo;
    eo.min_side_px = options.min_segment_side;
    const t::EvaluationTotals e = t::evaluateModel(cfg.out, folders.check, cfg.segmenter.load(), eo);
    std::printf("check: %s found in %d of %d frames (%.2f), false positives in %d of %d frames without it (%.2f)\n",
                cfg.name.c_str(), e.found, e.labelled, e.foundFraction(), e.fp_bagless, e.bagless,
                e.falsePositivesPerEmptyFrame());
  }
  std::printf("wrote %s (%zu templates) in %.1f s; use it with hog-detector --model %s\n", cfg.out.c_str(),
              model.templates.size(), clock.seconds(), cfg.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rgbd-teach: makes a whitened-hog model of your own object from its photos: pastes them into real "
               "RGB-D frames, learns from those composites and checks the model on backgrounds it did not learn "
               "from. Then: hog-detector --model OUT."};
  Config cfg;
  app.add_option("--name", cfg.name, "The object's name (its label in the composites and the model's record)")
      ->required();
  app.add_option("--photo", cfg.photos, "A photo of the object (repeat for more); the object should fill its middle")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--mask", cfg.masks,
                 "The object's mask of the photo of the same position (255 = object, same size); photos without "
                 "one are cut out with GrabCut")
      ->check(CLI::ExistingFile);
  app.add_option("--background", cfg.backgrounds,
                 "A real RGB-D frame to paste into: .pcd (organized), a folder of *_rgb/*_depth pairs, or "
                 "COLOR,DEPTH (default: the train backgrounds of --split-config)");
  app.add_option("--split-config", cfg.split_config, "The real material's split, for the default backgrounds")
      ->capture_default_str();
  app.add_option("--data-dir", cfg.data_dir, "The shared real data (default: the split config's data_dir)");
  app.add_option("--out", cfg.out, "Model file to write (JSON)")->required();
  app.add_option("--work", cfg.work, "Folder for the masks and composites (default: OUT without .json, + .work)");
  app.add_option("--composites-per-background", cfg.composites, "Composites per background and use")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  app.add_option("--negatives-per-background", cfg.negatives, "Bare frames (without the object) per background")
      ->capture_default_str()
      ->check(CLI::Range(0, 100));
  app.add_option("--check-every", cfg.check_every, "Every N-th background is held out for the check (0 = no check)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100));
  app.add_option("--min-height", cfg.min_height_m, "The object's smallest physical height (metres)")
      ->capture_default_str()
      ->check(CLI::Range(0.02, 3.0));
  app.add_option("--max-height", cfg.max_height_m, "Its largest (metres)")->capture_default_str()->check(CLI::Range(0.02, 3.0));
  app.add_option("--fp-weight", cfg.fp_weight, "In the threshold's objective, a false positive costs this many found frames")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--seed", cfg.seed, "Random seed: the same seed and inputs give the same model")->capture_default_str();
  rgbd::addFrameSegmenterOptions(app, cfg.segmenter);
  if (const int rc = rgbd::parseCommandLine(app, argc, argv); rc >= 0) return rc;
  if (cfg.masks.size() > cfg.photos.size()) {
    std::cerr << "rgbd-teach: " << cfg.masks.size() << " masks for " << cfg.photos.size() << " photos\n";
    return 1;
  }
  if (cfg.min_height_m > cfg.max_height_m) {
    std::cerr << "rgbd-teach: --min-height " << cfg.min_height_m << " is above --max-height " << cfg.max_height_m << "\n";
    return 1;
  }
  if (cfg.work.empty()) cfg.work = (fs::path(cfg.out).parent_path() / (fs::path(cfg.out).stem().string() + ".work")).string();
  spdlog::set_level(spdlog::level::warn);  // the trainer's per-term lines; the steps say what happens
  try {
    return teach(cfg);
  } catch (const std::exception& e) {
    std::cerr << "rgbd-teach: " << e.what() << "\n";
    return 1;
  }
}
