#include "rgbd/training/sources.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "rgbd/composite/cutout.hpp"
#include "rgbd/composite/split.hpp"
#include "rgbd/sequence_folder.hpp"
#include "rgbd/synth/generator.hpp"

namespace rgbd::training {

namespace {
// The network's evidence of a calibration frame, when there is a network.
std::optional<NetworkEvidence> evidenceOf(dnn::EvidenceExtractor* extractor, const cv::Mat& color,
                                          const Segmentation& seg) {
  if (!extractor) return std::nullopt;
  return extractor->compute(color, seg);
}
}  // namespace


namespace {

std::vector<cv::Rect> boxesOf(const std::vector<synth::LabelBox>& labels) {
  std::vector<cv::Rect> boxes;
  for (const auto& l : labels) boxes.push_back(l.box);
  return boxes;
}

std::vector<cv::Rect> boxesOf(const std::vector<BoxLabel>& labels) {
  std::vector<cv::Rect> boxes;
  for (const auto& l : labels) boxes.push_back(l.box);
  return boxes;
}

// The comma-separated fields of each data line of a CSV file with a header line.
std::vector<std::vector<std::string>> readCsv(const std::string& path, size_t min_fields) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("'" + path + "': cannot be read");
  std::vector<std::vector<std::string>> rows;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (n == 1 || line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string t; std::getline(ss, t, ',');) f.push_back(t);
    if (f.size() < min_fields)
      throw std::runtime_error("'" + path + "' line " + std::to_string(n) + ": " + std::to_string(f.size()) +
                               " fields, expected at least " + std::to_string(min_fields));
    rows.push_back(std::move(f));
  }
  return rows;
}

int toInt(const std::string& s, const std::string& path) {
  try {
    return std::stoi(s);
  } catch (const std::exception&) {
    throw std::runtime_error("'" + path + "': '" + s + "' is not a number");
  }
}

}  // namespace

std::vector<std::string> expandSequenceFolders(const std::string& path) {
  namespace fs = std::filesystem;
  if (fs::exists(fs::path(path) / "rgb.txt")) return {path};
  std::vector<std::string> out;
  if (fs::is_directory(path))
    for (const auto& e : fs::directory_iterator(path))
      if (e.is_directory() && fs::exists(e.path() / "rgb.txt")) out.push_back(e.path().string());
  if (out.empty()) throw std::runtime_error("'" + path + "': neither a sequence folder (rgb.txt) nor a folder of them");
  std::sort(out.begin(), out.end());
  return out;
}

int addGeneratedTemplateFrames(Trainer& trainer, const GeneratedScenes& scenes, int background_every,
                               FrameSegmenter* negatives) {
  int n = 0;
  for (int seed : scenes.seeds)
    for (const std::string& name : scenes.presets) {
      synth::SequenceSpec spec = synth::preset(name);
      spec.frames = scenes.frames;
      const synth::SequenceGenerator gen(spec, static_cast<uint64_t>(seed));
      for (int i = 0; i < gen.size(); ++i) {
        const synth::SynthFrame f = gen.render(i);
        if (n++ % background_every == 0) trainer.addBackground(f.frame.color);
        trainer.addPositives(f.frame.color, boxesOf(f.labels), false);
        if (negatives) trainer.addNegatives(f.frame.color, negatives->compute(f.frame), boxesOf(f.labels));
      }
    }
  return n;
}

int addGeneratedCalibrationFrames(Trainer& trainer, FrameSegmenter& segmenter, const GeneratedScenes& scenes,
                                  dnn::EvidenceExtractor* evidence) {
  int n = 0;
  for (int seed : scenes.seeds)
    for (const std::string& name : scenes.presets)
      for (int copy = 0; copy < (scenes.bagless_copies ? 2 : 1); ++copy) {
        synth::SequenceSpec spec = synth::preset(name);
        spec.frames = scenes.frames;
        if (copy == 1) {
          // The same room without its bags: frames where any detection is a false positive.
          if (spec.bags.empty()) continue;
          spec.bags.clear();
          spec.frames = std::max(1, scenes.frames / 2);
        }
        const synth::SequenceGenerator gen(spec, static_cast<uint64_t>(seed));
        for (int i = 0; i < gen.size(); ++i, ++n) {
          synth::SynthFrame f = gen.render(i);
          f.frame.seq = trainer.calibrationFrames();
          // The bag-less copy is the same room: the same scene.
          const Segmentation seg = segmenter.compute(f.frame);
          const std::optional<NetworkEvidence> e = evidenceOf(evidence, f.frame.color, seg);
          trainer.addCalibrationFrame(f.frame.color, seg, boxesOf(f.labels), false, name + "@" + std::to_string(seed),
                                      {}, e ? &*e : nullptr);
        }
      }
  return n;
}

std::vector<std::string> compositePhotos(const std::string& folder, size_t frames) {
  const std::string csv = (std::filesystem::path(folder) / "composites.csv").string();
  if (!std::filesystem::exists(csv)) return std::vector<std::string>(frames);
  std::vector<std::string> photos;
  for (const auto& f : readCsv(csv, 3)) {
    // A COCO cut-out is named <photo>_<annotation id>; a 32-px photo or a prototype is its own photo.
    const std::string& instance = f[2];
    const size_t cut = instance.rfind('_');
    if (instance == "-") photos.push_back("");
    else if (instance.rfind("coco", 0) == 0 && cut != std::string::npos) photos.push_back(instance.substr(0, cut));
    else photos.push_back(instance);
  }
  if (photos.size() != frames)
    throw std::runtime_error("'" + csv + "': " + std::to_string(photos.size()) + " rows for " + std::to_string(frames) +
                             " frames");
  return photos;
}

void addFolderTemplateFrames(Trainer& trainer, const std::string& folder, bool flip, bool positives,
                             FrameSegmenter* negatives) {
  const SequenceFolder seq = SequenceFolder::open(folder);
  const std::vector<std::string> photos = compositePhotos(folder, seq.size());
  for (size_t i = 0; i < seq.size(); ++i) {
    const RgbdFrame frame = seq.load(i);
    if (negatives && (positives || seq.labels(i).empty()))
      trainer.addNegatives(frame.color, negatives->compute(frame), boxesOf(seq.labels(i)));
    if (seq.labels(i).empty())
      trainer.addBackground(frame.color);
    else if (positives)
      trainer.addPositives(frame.color, boxesOf(seq.labels(i)), true, flip, photos[i]);
  }
}

namespace {
std::string sceneName(const std::string& folder) {
  std::filesystem::path p(folder);
  if (p.filename().empty()) p = p.parent_path();  // "dir/"
  return p.filename().string();
}
}  // namespace

int addFolderCalibrationFrames(Trainer& trainer, FrameSegmenter& segmenter, const std::string& folder,
                               dnn::EvidenceExtractor* evidence) {
  const SequenceFolder seq = SequenceFolder::open(folder);
  const std::vector<std::string> photos = compositePhotos(folder, seq.size());
  for (size_t i = 0; i < seq.size(); ++i) {
    RgbdFrame frame = seq.load(i);
    frame.seq = static_cast<int64_t>(i);
    // Composites of one background made with other seeds are the same scene: the folder's name.
    const Segmentation seg = segmenter.compute(frame);
    const std::optional<NetworkEvidence> e = evidenceOf(evidence, frame.color, seg);
    trainer.addCalibrationFrame(frame.color, seg, boxesOf(seq.labels(i)), true, sceneName(folder), photos[i],
                                e ? &*e : nullptr);
  }
  return static_cast<int>(seq.size());
}

std::vector<PhotoBox> readInstanceBoxes(const std::string& csv, const std::function<bool(const std::string&)>& keep) {
  std::vector<PhotoBox> out;
  for (const composite::InstanceRow& r : composite::readInstances(csv)) {
    if (!keep(std::filesystem::path(r.image).filename().string())) continue;
    PhotoBox p;
    p.image = r.image;
    p.mask = r.mask;
    p.box = r.box;
    p.photo = std::filesystem::path(r.image).stem().string();
    out.push_back(p);
  }
  return out;
}

std::vector<PhotoBox> readPhotoBoxes(const std::string& csv, const std::function<bool(const std::string&)>& keep) {
  const std::filesystem::path dir = std::filesystem::path(csv).parent_path();
  std::vector<PhotoBox> out;
  for (const auto& f : readCsv(csv, 5)) {
    if (!keep(std::filesystem::path(f[0]).filename().string())) continue;
    PhotoBox p;
    p.image = (dir / f[0]).string();
    const int x0 = toInt(f[1], csv), y0 = toInt(f[2], csv), x1 = toInt(f[3], csv), y1 = toInt(f[4], csv);
    p.box = cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
    out.push_back(p);
  }
  return out;
}

int addPhotoPositives(Trainer& trainer, const std::vector<PhotoBox>& photos) {
  int n = 0;
  for (const PhotoBox& p : photos) {
    cv::Mat bgr = cv::imread(p.image, cv::IMREAD_COLOR);
    if (bgr.empty()) throw std::runtime_error("photo '" + p.image + "': cannot be read");
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    const cv::Rect box = p.box & cv::Rect(0, 0, rgb.cols, rgb.rows);
    trainer.addPositives(rgb, {box}, true, true, p.photo);
    cv::Mat mask;
    if (p.mask.empty()) {
      // No mask: the middle of the box (its border is often background).
      mask = cv::Mat::zeros(rgb.size(), CV_8U);
      const cv::Rect inner(box.x + box.width / 5, box.y + box.height / 5, box.width * 3 / 5, box.height * 3 / 5);
      mask(inner).setTo(255);
    } else {
      mask = cv::imread(p.mask, cv::IMREAD_GRAYSCALE);
      if (mask.size() != rgb.size()) throw std::runtime_error("mask '" + p.mask + "': missing or not the photo's size");
    }
    trainer.addColourExamples(rgb, mask, p.photo);
    ++n;
  }
  return n;
}

std::vector<PhotoBox> trainInstances(const std::string& split_yaml, const std::string& data_dir) {
  const composite::SplitConfig split = composite::loadSplitConfig(split_yaml, data_dir);
  return readInstanceBoxes(split.instances_csv, [&](const std::string& name) {
    return split.trainPhoto(std::filesystem::path(name).stem().string());
  });
}

std::vector<PhotoBox> trainTinyPhotos(const std::string& split_yaml, const std::string& data_dir) {
  const composite::SplitConfig split = composite::loadSplitConfig(split_yaml, data_dir);
  return readPhotoBoxes(split.tiny_boxes_csv, [&](const std::string& name) {
    return !composite::tinyImageUnseen(name, split.tiny_unseen_modulus);
  });
}

}  // namespace rgbd::training
