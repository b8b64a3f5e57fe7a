#pragma once
// Where the trainer's frames come from (trainer.hpp): the project's generated scenes
// (rendered in process), TUM-layout sequence folders with labels.csv (real frames and
// composites of real objects in real frames: rgbd-composite), and object photos with
// boxes (the shared data's backpacks/instances.csv and backpacks-32px/boxes.csv).
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "rgbd/pipeline/frame_segmenter.hpp"
#include "rgbd/dnn_detector/segment_evidence.hpp"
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
/// With `negatives`, also each frame's segments that are not a bag as negative windows (the rooms' clutter).
int addGeneratedTemplateFrames(Trainer& trainer, const GeneratedScenes& scenes, int background_every,
                               FrameSegmenter* negatives = nullptr);
/// Second pass over generated scenes. Returns the frames added. `evidence`: the network's, made for
/// each frame as dnn-detector would (nullptr = none).
int addGeneratedCalibrationFrames(Trainer& trainer, FrameSegmenter& segmenter, const GeneratedScenes& scenes,
                                  dnn::EvidenceExtractor* evidence = nullptr);

/// A sequence folder (it has rgb.txt) as itself; a folder of sequence folders as those, in name
/// order (e.g. rgbd-composite's output). Throws std::runtime_error when it is neither.
std::vector<std::string> expandSequenceFolders(const std::string& path);

/// Per frame of a sequence folder, the photo its object was cut from: a COCO instance of
/// rgbd-composite's composites.csv without its annotation id ("cocomini_000000107438_1824141" ->
/// "cocomini_000000107438"), any other (a 32-px photo, a prototype) as it is; "" for a bare frame. No composites.csv: `frames` empty names. Throws
/// std::runtime_error naming the file when it has another number of rows than `frames`.
std::vector<std::string> compositePhotos(const std::string& folder, size_t frames);

/// First pass over a sequence folder: frames without a label feed the background statistics
/// (real backgrounds), labelled boxes are real positives (mirrored too when `flip`) when `positives`,
/// tagged with their photo (compositePhotos).
/// With `negatives` (hog term "logistic"), every frame is also segmented as the pipeline does and
/// its segments that are not the object become negative windows (Trainer::addNegatives).
void addFolderTemplateFrames(Trainer& trainer, const std::string& folder, bool flip, bool positives = true,
                             FrameSegmenter* negatives = nullptr);
/// Second pass over a sequence folder (real frames), each tagged with its photo (compositePhotos).
/// Returns the frames added.
int addFolderCalibrationFrames(Trainer& trainer, FrameSegmenter& segmenter, const std::string& folder,
                               dnn::EvidenceExtractor* evidence = nullptr);

/// An object in a photo: its box and, when there is one, its mask (255 = the object).
struct PhotoBox {
  std::string image, mask;  ///< absolute paths ("" = no mask)
  cv::Rect box;             ///< pixels of the image; max corner exclusive
  std::string photo;        ///< the photo as composites name it (instances.csv: the image's stem; "" = none)
};
/// backpacks/instances.csv (image,mask,x_min,y_min,x_max,y_max,...; paths relative to its folder),
/// the rows whose image passes `keep` (the file name of the image, e.g. "cocomini_000000215657.jpg").
/// Throws std::runtime_error naming the file and line on a malformed row.
std::vector<PhotoBox> readInstanceBoxes(const std::string& csv, const std::function<bool(const std::string&)>& keep);
/// backpacks-32px/boxes.csv (image,x_min,y_min,x_max,y_max; max inclusive), filtered likewise.
std::vector<PhotoBox> readPhotoBoxes(const std::string& csv, const std::function<bool(const std::string&)>& keep);

/// Positives from photos: each box (and its mirror) as a real positive window (boxes thinner than the
/// trainer's min_label_side are skipped); masked pixels (no mask: the middle 3/5 of the box) as bag colour. Returns the photos read;
/// throws naming an unreadable image or a mask of another size.
int addPhotoPositives(Trainer& trainer, const std::vector<PhotoBox>& photos);

/// The train side of the real material's split (config/composite.yaml, rgbd/composite/split.hpp):
/// instances of photos neither unseen nor excluded, and tiny photos not unseen. Throws
/// std::runtime_error naming the file on a bad split or list.
std::vector<PhotoBox> trainInstances(const std::string& split_yaml, const std::string& data_dir = "");
std::vector<PhotoBox> trainTinyPhotos(const std::string& split_yaml, const std::string& data_dir = "");

}  // namespace rgbd::training
