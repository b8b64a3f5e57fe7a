#pragma once
// Real backpacks cut out of photos with their instance masks (backpacks/instances.csv of the
// shared data: image,mask,x_min,y_min,x_max,y_max,... with masks 255 = backpack).
#include <opencv2/core.hpp>
#include <set>
#include <string>
#include <vector>

namespace rgbd::composite {

struct BackpackCutout {
  std::string name;   ///< the mask's file stem, e.g. "cocomini_000000215657_1166581"
  std::string photo;  ///< the photo's file stem, e.g. "cocomini_000000215657" (the split's unit)
  cv::Mat rgb;        ///< CV_8UC3 RGB, cropped to the mask's bounding box
  cv::Mat mask;       ///< CV_8UC1, same size, 255 = backpack
};

/// The photo's file stem of an instances.csv image path ("images/x.jpg" -> "x").
std::string photoStem(const std::string& path);

/// One row of instances.csv: the photo and mask paths resolved against the file's folder, and
/// the box x_min, y_min, x_max, y_max (pixels, max exclusive).
struct InstanceRow {
  std::string image, mask;
  cv::Rect box;
};

/// Every row of instances.csv (after its header). Throws std::runtime_error with a one-line
/// reason naming the file (and the line) when it cannot be read or a row is short or not numbers.
std::vector<InstanceRow> readInstances(const std::string& instances_csv);

/// Reads instances.csv (paths relative to its folder) and keeps the instances whose photo is
/// (unseen = true) or is not (unseen = false) in unseen_photos. Throws std::runtime_error with
/// a one-line reason naming the file when the csv, an image or a mask cannot be read or is empty.
std::vector<BackpackCutout> loadCutouts(const std::string& instances_csv, const std::set<std::string>& unseen_photos,
                                        bool unseen, const std::set<std::string>& excluded_photos = {});

}  // namespace rgbd::composite
