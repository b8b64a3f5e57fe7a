#include "rgbd/composite/cutout.hpp"

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace rgbd::composite {

namespace fs = std::filesystem;

std::string photoStem(const std::string& path) { return fs::path(path).stem().string(); }

namespace {

BackpackCutout cut(const fs::path& image_path, const fs::path& mask_path) {
  const cv::Mat bgr = cv::imread(image_path.string(), cv::IMREAD_COLOR);
  if (bgr.empty()) throw std::runtime_error(image_path.string() + ": cannot read the photo");
  cv::Mat mask = cv::imread(mask_path.string(), cv::IMREAD_GRAYSCALE);
  if (mask.empty()) throw std::runtime_error(mask_path.string() + ": cannot read the mask");
  if (mask.size() != bgr.size()) throw std::runtime_error(mask_path.string() + ": mask and photo differ in size");
  cv::threshold(mask, mask, 127, 255, cv::THRESH_BINARY);
  const cv::Rect box = cv::boundingRect(mask);
  if (box.area() == 0) throw std::runtime_error(mask_path.string() + ": the mask is empty");
  BackpackCutout c;
  c.name = mask_path.stem().string();
  c.photo = image_path.stem().string();
  cv::cvtColor(bgr(box), c.rgb, cv::COLOR_BGR2RGB);
  c.mask = mask(box).clone();
  return c;
}

}  // namespace

std::vector<BackpackCutout> loadCutouts(const std::string& instances_csv, const std::set<std::string>& unseen_photos,
                                        bool unseen, const std::set<std::string>& excluded_photos) {
  std::ifstream in(instances_csv);
  if (!in) throw std::runtime_error(instances_csv + ": cannot read the backpack instances");
  const fs::path dir = fs::path(instances_csv).parent_path();
  std::string line;
  std::getline(in, line);  // header
  std::vector<BackpackCutout> out;
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string image, mask;
    if (!std::getline(ss, image, ',') || !std::getline(ss, mask, ',') || image.empty() || mask.empty())
      throw std::runtime_error(instances_csv + ":" + std::to_string(row) + ": expected image,mask,...");
    if ((unseen_photos.count(photoStem(image)) > 0) != unseen || excluded_photos.count(photoStem(image))) continue;
    out.push_back(cut(dir / image, dir / mask));
  }
  return out;
}

}  // namespace rgbd::composite
