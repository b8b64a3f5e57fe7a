#pragma once
// Where the trainer's frames come from (trainer.hpp): the project's generated scenes
// (rendered in process), TUM-layout sequence folders with labels.csv (real frames and
// composites of real objects in real frames: rgbd-composite), and object photos with
// boxes (the shared data's backpacks/instances.csv and backpacks-32px/boxes.csv).
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "rgbd/segmenter/frame_segmenter.hpp"
#include "rgbd/training/trainer.hpp"

namespace rgbd::training {

/// Generated scenes: every preset, rendered with every seed, `frames` frames each.
struct GeneratedScenes {
  std::vector<std::string> presets;
  std::vector<int> seeds;
  int frames = 8;
  /// Calibration only: also each preset's room with its bags removed (half the frames).
  bool bagless_copies = true;
};

/// First pass over generated scenes: background from every `background_every`-th frame, bag boxes
/// as generated positives. Returns the frames rendered.
int addGeneratedTemplateFrames(Trainer& trainer, const GeneratedScenes& scenes, int background_every);
/// Second pass over generated scenes. Returns the frames added.
int addGeneratedCalibrationFrames(Trainer& trainer, FrameSegmenter& segmenter, const GeneratedScenes& scenes);

/// A sequence folder (it has rgb.txt) as itself; a folder of sequence folders as those, in name
/// order (e.g. rgbd-composite's output). Throws std::runtime_error when it is neither.
std::vector<std::string> expandSequenceFolders(const std::string& path);

/// First pass over a sequence folder: frames without a label feed the background statistics
/// (real backgrounds), labelled boxes are real positives (mirrored too when `flip`).
void addFolderTemplateFrames(Trainer& trainer, const std::string& folder, bool flip);
/// Second pass over a sequence folder (real frames). Returns the frames added.
int addFolderCalibrationFrames(Trainer& trainer, FrameSegmenter& segmenter, const std::string& folder);

/// An object in a photo: its box and, when there is one, its mask (255 = the object).
struct PhotoBox {
  std::string image, mask;  ///< absolute paths ("" = no mask)
  cv::Rect box;             ///< pixels of the image; max corner exclusive
};
/// backpacks/instances.csv (image,mask,x_min,y_min,x_max,y_max,...; paths relative to its folder),
/// the rows whose image passes `keep` (the file name of the image, e.g. "cocomini_000000215657.jpg").
/// Throws std::runtime_error naming the file and line on a malformed row.
std::vector<PhotoBox> readInstanceBoxes(const std::string& csv, const std::function<bool(const std::string&)>& keep);
/// backpacks-32px/boxes.csv (image,x_min,y_min,x_max,y_max; max inclusive), filtered likewise.
std::vector<PhotoBox> readPhotoBoxes(const std::string& csv, const std::function<bool(const std::string&)>& keep);

/// Positives from photos: each box (and its mirror) as a real positive window (boxes thinner than the
/// trainer's min_label_side are skipped); masked pixels as bag colour. Returns the photos read;
/// throws naming an unreadable image or a mask of another size.
int addPhotoPositives(Trainer& trainer, const std::vector<PhotoBox>& photos);

/// The split of the real material into train and unseen (config/composite.yaml, which rgbd-composite
/// reads too): the trainer takes only the train side.
struct RealSplit {
  std::string data_dir;                   ///< absolute or relative to the working directory
  std::string instances_csv, tiny_csv;    ///< under data_dir
  std::vector<std::string> unseen_photos; ///< photo stems, e.g. "cocomini_000000215657"
  int tiny_unseen_modulus = 5;            ///< tiny photo n is unseen when n % this == 0

  /// Reads the YAML; data_dir "" = the file's data_dir, relative to the parent of the file's folder
  /// (the project root). Throws std::runtime_error naming the file and the key.
  static RealSplit load(const std::string& yaml, const std::string& data_dir = "");
  bool unseenPhoto(const std::string& image_name) const;
  bool unseenTiny(const std::string& image_name) const;
  /// The train side: instances of photos not unseen; tiny photos not unseen.
  std::vector<PhotoBox> trainInstances() const;
  std::vector<PhotoBox> trainTinyPhotos() const;
};

/// The number n of an image name like "n02769748_<n>.JPEG" (-1 when there is none).
int imageNumber(const std::string& name);

}  // namespace rgbd::training
