// rgbd-train-detector: learns the whitened-hog model (rgbd/hog_detector/whitened.hpp)
// with the training library (rgbd/training/trainer.hpp) from the project's
// own generated scenes (rendered in process), real sequence folders (composites of real
// objects in real frames: rgbd-composite), object photos with boxes and masks, and optional
// prototype photos; or evaluates a model (--evaluate). Deterministic: the same options give
// the same file.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "rgbd/dnn_detector/options.hpp"
#include "rgbd/hog_detector/prototype.hpp"
#include "rgbd/sequence_folder.hpp"
#include "rgbd/training/evaluate.hpp"
#include "rgbd/training/sources.hpp"
#include "rgbd/training/trainer.hpp"
#include "rgbd/synth/generator.hpp"

namespace t = rgbd::training;

namespace {

struct Config {
  std::string out, template_seeds = "11,12", calib_seeds = "21,22,23", presets;
  std::vector<std::string> photos, background_dirs, real_template_dirs, real_background_dirs, real_calib_dirs;
  bool split_instances = false;
  std::string split_config, data_dir;
  int frames = 8, background_every = 8;
  bool generated_templates = true, bagless_copies = true, generated_negatives = false;
  t::TrainerOptions trainer;
  rgbd::FrameSegmenterOptions segmenter;
  std::string evaluate_model, evaluate_terms = "auto";
  std::string network, dnn_config;  ///< the network's evidence: its file ("off" = none) and dnn-detector's YAML
  std::vector<std::string> evaluate_dirs;
  double evaluate_threshold = -1;
  bool per_frame = false;
};

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string x; std::getline(ss, x, ',');)
    if (!x.empty()) out.push_back(x);
  return out;
}

std::vector<int> parseInts(const std::string& s) {
  std::vector<int> out;
  for (const std::string& x : splitList(s)) out.push_back(std::stoi(x));
  return out;
}

void addSourceOptions(CLI::App& app, Config& c) {
  app.add_option("--out", c.out, "Model file to write (JSON); required unless --evaluate");
  app.add_option("--template-seeds", c.template_seeds,
                 "rgbd-synth seeds of the frames for background statistics and templates (the evaluation suite uses "
                 "seed 1; empty = no generated template frames)")
      ->capture_default_str();
  app.add_option("--calib-seeds", c.calib_seeds,
                 "Seeds of the generated frames that fit the terms, weights and thresholds (empty = none)")
      ->capture_default_str();
  app.add_option("--frames", c.frames, "Frames per preset and seed")->capture_default_str()->check(CLI::Range(1, 1000));
  app.add_option("--presets", c.presets, "Comma-separated preset names (default: all 13 of rgbd-synth --list)");
  app.add_option("--prototype", c.photos, "A photo of an object (whole image = the object); one template each")
      ->check(CLI::ExistingFile);
  app.add_flag("--generated-templates,!--no-generated-templates", c.generated_templates,
               "Templates from the bags of the template frames (k-means of their HOG)")
      ->capture_default_str();
  app.add_flag("--bagless-copies,!--no-bagless-copies", c.bagless_copies,
               "Also calibrate on each preset's room with its bags removed (half the frames)")
      ->capture_default_str();
  app.add_option("--background", c.background_dirs,
                 "Also accumulate background statistics over every frame of this sequence folder (unlabelled use)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--background-every", c.background_every,
                 "Background statistics from every N-th generated template frame (~0.3 s per frame)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--real-templates", c.real_template_dirs,
                 "A labelled sequence folder of real frames, or a folder of them (e.g. rgbd-composite's train split): labelled boxes are "
                 "real positives (and their mirror images), frames without a label real background")
      ->check(CLI::ExistingDirectory);
  app.add_option("--real-background", c.real_background_dirs,
                 "A labelled sequence folder of real frames, or a folder of them: only its frames without a label, as "
                 "background statistics")
      ->check(CLI::ExistingDirectory);
  app.add_option("--real-calib", c.real_calib_dirs,
                 "A labelled sequence folder of real frames, or a folder of them, for the terms, weights and thresholds")
      ->check(CLI::ExistingDirectory);
  app.add_option("--split-config", c.split_config,
                 "The real material's split (config/composite.yaml): the train side's backpack photos "
                 "(backpacks/instances.csv, not unseen_photos) and tiny photos (backpacks-32px, n % unseen_modulus != 0) "
                 "become real positives (with their mirror images), their mask pixels bag colour")
      ->check(CLI::ExistingFile);
  app.add_flag("--split-instances,!--no-split-instances", c.split_instances,
               "With --split-config: also the train side's masked instance photos (the composites' own backpacks) "
               "as positives and colour, not only the tiny photos")
      ->capture_default_str();
  app.add_option("--data-dir", c.data_dir, "The shared real data (default: the split config's data_dir)");
}

// The templates: how many, their window, blur and kind.
void addTemplateOptions(CLI::App& app, Config& c) {
  t::TrainerOptions& o = c.trainer;
  app.add_option("--clusters", o.clusters, "Templates from the generated positives (k-means clusters; 0 = none)")
      ->capture_default_str()
      ->check(CLI::Range(0, 64));
  app.add_option("--real-clusters", o.real_clusters, "Templates from the real positives (k-means clusters; 0 = none)")
      ->capture_default_str()
      ->check(CLI::Range(0, 64));
  app.add_option("--photo-folds", o.photo_folds,
                 "Cross-fit the calibration by photo: a calibration composite is scored by the real clusters and the "
                 "shape and colour ratios rebuilt without its photo's fold (photos dealt in name order into this many "
                 "folds), as objects at run time come from photos the model never saw (0 = off)")
      ->capture_default_str()
      ->check(CLI::Range(0, 20));
  app.add_option("--window-cells", o.window_cells, "Canonical window side in 8-px cells")
      ->capture_default_str()
      ->check(CLI::Range(3, 12));
  app.add_option("--margin-cells", o.margin_cells, "Cells around a segment box in which the window slides")
      ->capture_default_str()
      ->check(CLI::Range(0, 4));
  app.add_option("--box-scales", o.box_scales, "Box sizes searched, in windows (1 = the box is the window)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--blur-sigma", o.blur_sigma,
                 "Gaussian blur (pixels of the 64-px canonical window) before every HOG of the model (0 = none)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 8.0));
  app.add_option("--hog-term", o.hog_term,
                 "The HOG term's templates: lda (k-means centres of the positives, whitened by the background "
                 "statistics) or logistic (one template learned against the segments of the --real-templates and "
                 "--real-background frames that are not the object: real clutter)")
      ->capture_default_str()
      ->check(CLI::IsMember({"lda", "logistic"}));
  app.add_flag("--generated-negatives,!--no-generated-negatives", c.generated_negatives,
               "--hog-term logistic: also the segments of the generated template frames that are not a bag as "
               "negatives (the rooms' clutter)")
      ->capture_default_str();
  app.add_option("--hog-ridge", o.hog_ridge, "--hog-term logistic: ridge on the template's weights")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--lambda", o.lambda_factor, "Regulariser: lambda = this x the mean variance of a HOG value")
      ->capture_default_str();
}

// The terms' weights and the threshold's objective.
void addThresholdOptions(CLI::App& app, Config& c) {
  t::TrainerOptions& o = c.trainer;
  app.add_option("--max-fp-rate", o.objective.max_fp_rate,
                 "Threshold choice: the most correct calibration frames with at most this many false positives per "
                 "frame without a bag (< 0: --fp-weight's trade-off instead)")
      ->capture_default_str();
  app.add_option("--fp-weight", o.objective.fp_weight,
                 "Threshold choice maximises correct frames - this x false positives on the calibration frames")
      ->capture_default_str();
  app.add_option("--real-frame-weight", o.objective.real_weight,
                 "In the threshold objective a real calibration frame counts this many generated ones")
      ->capture_default_str();
  app.add_option("--generated-fp-cap", o.objective.generated_fp_cap,
                 "Threshold choice on the real calibration frames alone (correct - --fp-weight x false positives), "
                 "among the thresholds that keep the generated frames without a bag within this many false positives "
                 "per frame (< 0: off)")
      ->capture_default_str();
  app.add_option("--photo-colour-weight", o.photo_colour_weight,
                 "Weight of a photo-mask pixel in the bag colour histogram, against a segment pixel")
      ->capture_default_str();
  app.add_option("--margin-weight", o.margin_weight,
                 "Weight of a segment's margin over its frame's other segments, per unit of z (< 0: searched, 0 to 2)")
      ->capture_default_str();
  app.add_option("--direction-shape-max", o.direction_shape_max,
                 "Direction search: the largest shape weight per unit of z (12 steps from 0)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--direction-colour-max", o.direction_colour_max,
                 "Direction search: the largest colour weight per unit of z (12 steps from 0)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--min-label-side", o.min_label_side, "Bag boxes thinner than this (pixels) are not positives")
      ->capture_default_str();
  app.add_option("--whitened-min-side", o.min_segment_side, "As hog-detector's: thinner segment boxes are not scored")
      ->capture_default_str();
  app.add_option("--min-segment-points", o.min_segment_points,
                 "Segments of fewer cloud points are not negatives and not scored (stored in the model)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
}

void addCombinerOptions(CLI::App& app, Config& c) {
  t::TrainerOptions& o = c.trainer;
  app.add_option("--combiner", o.combiner,
                 "How the terms combine: logistic (a weighted sum of the HOG, shape and colour terms) or forest (a "
                 "regression forest over their raw features; its threshold on held-out predictions, by scene)")
      ->capture_default_str()
      ->check(CLI::IsMember({"logistic", "forest"}));
  app.add_option("--forest-trees", o.forest.forest.trees, "--combiner forest: trees")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--forest-depth", o.forest.forest.max_depth, "--combiner forest: deepest split")
      ->capture_default_str()
      ->check(CLI::Range(1, 30));
  app.add_option("--forest-min-leaf", o.forest.forest.min_leaf, "--combiner forest: fewest samples to split a node")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  app.add_option("--forest-folds", o.forest.folds, "--combiner forest: held-out folds (by scene) for the threshold")
      ->capture_default_str()
      ->check(CLI::Range(2, 20));
}

// The network's terms (issue #32): the evidence is made as dnn-detector makes it (its YAML).
void addNetworkOptions(CLI::App& app, Config& c) {
  t::TrainerOptions& o = c.trainer;
  app.add_option("--network", c.network,
                 "The network whose evidence the calibration frames get (default: dnn-detector's YAML's, else the "
                 "build's; absent or 'off': a model without network terms)");
  app.add_option("--dnn-config", c.dnn_config, "dnn-detector YAML: how the evidence is made (default config/dnn-detector.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--network-ridge", o.network_ridge, "Ridge of the embedding's logistic model (standardised values)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--network-folds", o.network_folds,
                 "The embedding logits of the calibration are cross-fitted in this many folds by scene x by photo")
      ->capture_default_str()
      ->check(CLI::Range(2, 20));
  app.add_option("--default-terms", o.default_terms,
                 "The terms that decide by default (the model's default_terms): auto = all, the network's too")
      ->capture_default_str();
}

void addEvaluateOptions(CLI::App& app, Config& c) {
  app.add_option("--evaluate", c.evaluate_model,
                 "Instead of training: run this model on the sequence folders given after it and print, per folder, "
                 "the fraction of labelled frames found and the false positives per frame without a bag")
      ->check(CLI::ExistingFile);
  app.add_option("--evaluate-terms", c.evaluate_terms,
                 "--evaluate: terms (as hog-detector --whitened-terms; auto = the model's default)")
      ->capture_default_str();
  app.add_option("--evaluate-threshold", c.evaluate_threshold, "--evaluate: threshold (< 0 = the model's)")
      ->capture_default_str();
  app.add_flag("--per-frame", c.per_frame, "--evaluate: also print each frame's best hypothesis and the best one on the bag");
  app.add_option("sequences", c.evaluate_dirs, "--evaluate: sequence folders (labels.csv; a frame without a label has "
                                               "no bag)")
      ->check(CLI::ExistingDirectory);
}

// First pass over every source: background statistics and positives; then the templates.
void firstPass(t::Trainer& trainer, const Config& c, const t::GeneratedScenes& scenes, rgbd::FrameSegmenter& segmenter,
               nlohmann::json& record) {
  // The logistic HOG term learns against the real frames' own segments.
  rgbd::FrameSegmenter* negatives = c.trainer.hog_term == "logistic" ? &segmenter : nullptr;
  if (!scenes.seeds.empty())
    t::addGeneratedTemplateFrames(trainer, scenes, c.background_every, c.generated_negatives ? negatives : nullptr);
  for (const std::string& dir : c.background_dirs) {
    const rgbd::SequenceFolder seq = rgbd::SequenceFolder::open(dir);
    for (size_t i = 0; i < seq.size(); ++i) trainer.addBackground(seq.load(i).color);
  }
  for (const std::string& dir : c.real_template_dirs)
    for (const std::string& seq : t::expandSequenceFolders(dir)) t::addFolderTemplateFrames(trainer, seq, true, true, negatives);
  for (const std::string& dir : c.real_background_dirs)
    for (const std::string& seq : t::expandSequenceFolders(dir)) t::addFolderTemplateFrames(trainer, seq, false, false, negatives);
  if (!c.split_config.empty()) {
    if (c.split_instances)
      record["backpack_photos"] = t::addPhotoPositives(trainer, t::trainInstances(c.split_config, c.data_dir));
    record["tiny_photos"] = t::addPhotoPositives(trainer, t::trainTinyPhotos(c.split_config, c.data_dir));
    record["split_config"] = c.split_config;
  }
  for (const std::string& path : c.photos) trainer.addPhotoTemplate(rgbd::loadPrototype(path), "photo: " + path);
  trainer.buildTemplates();
}

// The network's evidence for the calibration frames (nullptr: none, the model gets no network term).
std::unique_ptr<rgbd::dnn::EvidenceExtractor> networkEvidence(const Config& c) {
  if (c.network == "off") return nullptr;
  rgbd::dnn::EvidenceParams p = rgbd::loadEvidenceParams(c.dnn_config);
  if (!c.network.empty()) p.network = c.network;
  if (p.network.empty()) p.network = rgbd::dnn::defaultNetworkPath();
  if (!std::filesystem::exists(p.network)) {
    if (!c.network.empty()) throw std::runtime_error("model '" + p.network + "': no such file");
    spdlog::warn("no network at {}: the model is trained without the network's terms", p.network);
    return nullptr;
  }
  return std::make_unique<rgbd::dnn::EvidenceExtractor>(p);
}

int train(const Config& c) {
  const auto t_start = std::clock();
  std::vector<std::string> presets = c.presets.empty() ? rgbd::synth::presetNames() : splitList(c.presets);
  for (const std::string& p : presets) rgbd::synth::preset(p);  // throws naming the valid ones
  const std::vector<int> tseeds = parseInts(c.template_seeds), cseeds = parseInts(c.calib_seeds);
  if (c.generated_negatives && c.trainer.hog_term != "logistic")
    throw std::invalid_argument("--generated-negatives needs --hog-term logistic (LDA templates take no negatives)");
  if (cseeds.empty() && c.real_calib_dirs.empty())
    throw std::invalid_argument("nothing to calibrate on: give --calib-seeds or --real-calib");
  t::TrainerOptions options = c.trainer;
  if (!c.generated_templates || tseeds.empty()) options.clusters = 0;
  const std::unique_ptr<rgbd::dnn::EvidenceExtractor> evidence = networkEvidence(c);
  if (evidence) options.network_features = evidence->features();
  t::Trainer trainer(options);
  nlohmann::json record = {{"tool", "rgbd-train-detector"}, {"template_seeds", tseeds},   {"calib_seeds", cseeds},
                           {"frames_per_preset", c.frames}, {"presets", presets},         {"photos", c.photos},
                           {"background_dirs", c.background_dirs}, {"fp_weight", options.objective.fp_weight},
                           {"bagless_copies", c.bagless_copies},   {"segmenter_mode", c.segmenter.mode}};
  if (options.combiner == "forest")  // (logistic models keep the record they had before the forest)
    record["forest"] = {{"trees", options.forest.forest.trees}, {"max_depth", options.forest.forest.max_depth},
                        {"min_leaf", options.forest.forest.min_leaf}, {"folds", options.forest.folds}};
  rgbd::FrameSegmenter segmenter(c.segmenter.load());
  if (options.hog_term != "lda") record["hog_term"] = {{"kind", options.hog_term}, {"ridge", options.hog_ridge}};
  firstPass(trainer, c, {presets, tseeds, c.frames, c.bagless_copies}, segmenter, record);
  if (options.hog_term != "lda") record["hog_term"]["negative_windows"] = trainer.negatives();
  if (!c.real_template_dirs.empty()) record["real_template_dirs"] = c.real_template_dirs;
  if (!c.real_background_dirs.empty()) record["real_background_dirs"] = c.real_background_dirs;
  // Second pass: the calibration frames, segmented as the pipeline does.
  if (!cseeds.empty())
    t::addGeneratedCalibrationFrames(trainer, segmenter, {presets, cseeds, c.frames, c.bagless_copies}, evidence.get());
  for (const std::string& dir : c.real_calib_dirs)
    for (const std::string& seq : t::expandSequenceFolders(dir))
      t::addFolderCalibrationFrames(trainer, segmenter, seq, evidence.get());
  if (evidence) record["network"] = std::filesystem::path(evidence->params().network).filename().string();
  if (!c.real_calib_dirs.empty()) record["real_calib_dirs"] = c.real_calib_dirs;
  // Every calibration segment's raw terms, to study combiners outside the tool (README).
  if (const char* dump = std::getenv("RGBD_TRAIN_DUMP")) trainer.writeSamples(dump);
  const rgbd::whitened::Model model = trainer.finish(record);
  model.save(c.out);
  spdlog::info("wrote {} ({} templates) in {:.1f} s CPU", c.out, model.templates.size(),
               static_cast<double>(std::clock() - t_start) / CLOCKS_PER_SEC);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rgbd-train-detector: learns the whitened-hog model (LDA templates, background HOG statistics, shape "
               "and colour terms, combiner weights and thresholds) from generated scenes, real labelled frames and "
               "photos; writes a JSON model file for hog-detector --model / rgbd-eval --model"};
  Config c;
  addSourceOptions(app, c);
  addTemplateOptions(app, c);
  addThresholdOptions(app, c);
  addCombinerOptions(app, c);
  addNetworkOptions(app, c);
  rgbd::addFrameSegmenterOptions(app, c.segmenter);
  addEvaluateOptions(app, c);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (std::getenv("RGBD_TRAIN_DEBUG")) spdlog::set_level(spdlog::level::debug);
  try {
    if (!c.evaluate_model.empty()) {
      t::EvaluationOptions eo{c.evaluate_terms, c.evaluate_threshold, c.trainer.min_segment_side, c.per_frame,
                              c.network, c.dnn_config};
      t::evaluateModel(c.evaluate_model, c.evaluate_dirs, c.segmenter.load(), eo);
      return 0;
    }
    if (c.out.empty()) {
      std::cerr << "rgbd-train-detector: give --out FILE (or --evaluate MODEL SEQ...)\n";
      return 2;
    }
    return train(c);
  } catch (const std::exception& e) {
    std::cerr << "rgbd-train-detector: " << e.what() << "\n";
    return 1;
  }
}
