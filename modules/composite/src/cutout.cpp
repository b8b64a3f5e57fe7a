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

std::vector<InstanceRow> readInstances(const std::string& instances_csv) {
  std::ifstream in(instances_csv);
  if (!in) throw std::runtime_error(instances_csv + ": cannot read the backpack instances");
  const fs::path dir = fs::path(instances_csv).parent_path();
  std::string line;
  std::getline(in, line);  // header
  std::vector<InstanceRow> out;
  for (int row = 2; std::getline(in, line); ++row) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string t; f.size() < 6 && std::getline(ss, t, ',');) f.push_back(t);
    const std::string where = instances_csv + ":" + std::to_string(row) + ": ";
    if (f.size() < 6 || f[0].empty() || f[1].empty())
      throw std::runtime_error(where + "expected image,mask,x_min,y_min,x_max,y_max,...");
    int v[4];
    for (int k = 0; k < 4; ++k) {
      try {
        size_t used = 0;
        v[k] = std::stoi(f[2 + k], &used);
        if (used != f[2 + k].size()) throw std::invalid_argument(f[2 + k]);
      } catch (const std::exception&) {
        throw std::runtime_error(where + "'" + f[2 + k] + "' is not a number");
      }
    }
    out.push_back({(dir / f[0]).string(), (dir / f[1]).string(), cv::Rect(v[0], v[1], v[2] - v[0], v[3] - v[1])});
  }
  return out;
}

std::vector<BackpackCutout> loadCutouts(const std::string& instances_csv, const std::set<std::string>& unseen_photos,
                                        bool unseen, const std::set<std::string>& excluded_photos) {
  std::vector<BackpackCutout> out;
  for (const InstanceRow& r : readInstances(instances_csv)) {
    const std::string photo = photoStem(r.image);
    if ((unseen_photos.count(photo) > 0) != unseen || excluded_photos.count(photo)) continue;
    out.push_back(cut(r.image, r.mask));
  }
  return out;
}

}  // namespace rgbd::composite
