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
  double resolution = 1;  ///< cut-out pixels per photo pixel (the 32-px photos are upscaled to be cut out)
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

/// The object's pixels (255) of a photo without a mask: GrabCut from `rect` (pixels outside it
/// are background), then its largest connected part. Photos that have no mask go through here.
cv::Mat grabCutMask(const cv::Mat& bgr, const cv::Rect& rect);

/// A photo whose object fills its middle, cut out by GrabCut from a rectangle 5% inside the
/// border; photo = name = the file stem. Throws std::runtime_error naming the file when it cannot
/// be read or nothing is cut out.
BackpackCutout photoCutout(const std::string& path);

/// The 32-px photos of backpacks-32px (boxes.csv: image,x_min,y_min,x_max,y_max, max inclusive,
/// paths relative to its folder) whose unseen side is `unseen` (tinyImageUnseen with modulus)
/// and whose box is at least min_side pixels wide and high: each upscaled 4x (bicubic) and cut
/// out by GrabCut inside its box (the photo's border replicated around it, so that a box that
/// fills the photo still has background outside); a photo where GrabCut keeps under a quarter of
/// the box is left out. Throws std::runtime_error naming the file.
std::vector<BackpackCutout> loadTinyCutouts(const std::string& boxes_csv, int modulus, bool unseen, int min_side);

/// Reads instances.csv (paths relative to its folder) and keeps the instances whose photo is
/// (unseen = true) or is not (unseen = false) in unseen_photos. Throws std::runtime_error with
/// a one-line reason naming the file when the csv, an image or a mask cannot be read or is empty.
std::vector<BackpackCutout> loadCutouts(const std::string& instances_csv, const std::set<std::string>& unseen_photos,
                                        bool unseen, const std::set<std::string>& excluded_photos = {});

}  // namespace rgbd::composite
