#pragma once
// The split of the real material into train and unseen, read from config/composite.yaml:
// the one source of truth that rgbd-composite, the trainer and the README follow.
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "rgbd/camera_model.hpp"

namespace rgbd::composite {

/// One background: a real frame (or a few consecutive frames) written as one sequence.
struct Background {
  std::string name;                     ///< the sequence's folder name, e.g. "learn1"
  std::string path;                     ///< as in the yaml, relative to the data dir
  std::string uri;                      ///< for rgbd::capture::openSource, absolute paths
  double depth_units_per_metre = 1000;  ///< image pairs' depth value per metre (TUM: 5000)
  /// Image pairs' intrinsics (keys fx, fy, cx, cy; pixels of the image as stored), when the yaml
  /// gives them; else the source's default (525, 525, centre).
  std::optional<CameraModel> camera;
  double scale = 1;                     ///< frames resized by this factor, intrinsics with them
  bool all_negatives = false;           ///< `negatives: all`: every frame is also written bare
};

struct SplitConfig {
  std::string data_dir;                ///< absolute or relative to the working directory
  std::string instances_csv;           ///< data_dir/backpacks/instances.csv
  std::set<std::string> unseen_photos; ///< photo stems whose instances are unseen
  /// Photo stems neither side uses (optional key backpacks.excluded_photos): a split nested in
  /// the train side, for choosing a model, leaves the real unseen photos out this way.
  std::set<std::string> excluded_photos;
  /// True when the trainer may use a photo: neither unseen nor excluded.
  bool trainPhoto(const std::string& stem) const { return !unseen_photos.count(stem) && !excluded_photos.count(stem); }
  std::string tiny_boxes_csv;          ///< data_dir/backpacks-32px/boxes.csv
  int tiny_unseen_modulus = 5;         ///< n02769748_<n>.JPEG is unseen when n % modulus == 0
  int tiny_min_side = 20;              ///< tiny photos whose box is narrower (pixels) are not composited
  /// Photos without a mask (cut out by GrabCut) of backpacks that are not COCO images, so that the
  /// COCO-trained networks never saw them (optional key novel.unseen_prototypes): unseen only.
  std::vector<std::string> unseen_prototypes;
  std::vector<Background> train, unseen;
  const std::vector<Background>& backgrounds(bool unseen_split) const { return unseen_split ? unseen : train; }
};

/// A background's entry: a path (.pcd: an organized cloud; a folder: its *_rgb/*_depth pairs), or
/// {path, name, depth_units_per_metre, fx, fy, cx, cy, scale, negatives} where path is "COLOR,DEPTH"
/// (an image pair; .ppm: the NYU raw frame) or a list of such pairs (one room's frames).
/// Reads the yaml. data_dir comes from data_dir_override when not empty, else from the yaml's
/// data_dir, relative to the project root (the parent of the yaml's folder). Throws
/// std::runtime_error "FILE: reason" on a missing file, a missing or bad key, a background in
/// both splits or two backgrounds of one name.
SplitConfig loadSplitConfig(const std::string& yaml_path, const std::string& data_dir_override = "");

/// True when a backpacks-32px image ("images/n02769748_15.JPEG") is in the unseen split;
/// throws std::invalid_argument when the name has no "_<n>." index.
bool tinyImageUnseen(const std::string& image, int modulus);

}  // namespace rgbd::composite
