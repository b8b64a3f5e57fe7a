#include "rgbd/composite/cutout.hpp"

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "rgbd/composite/split.hpp"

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

cv::Mat grabCutMask(const cv::Mat& bgr, const cv::Rect& rect) {
  cv::Mat gc(bgr.size(), CV_8UC1, cv::Scalar(cv::GC_BGD)), bg_model, fg_model;
  cv::grabCut(bgr, gc, rect & cv::Rect(0, 0, bgr.cols, bgr.rows), bg_model, fg_model, 5, cv::GC_INIT_WITH_RECT);
  cv::Mat fg = (gc == cv::GC_FGD) | (gc == cv::GC_PR_FGD);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(fg, labels, stats, centroids, 8);
  int best = 0;
  for (int i = 1; i < n; ++i)
    if (!best || stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = i;
  return best ? cv::Mat(labels == best) : fg;
}

namespace {

// The cut-out of the mask's bounding box; throws naming `what` when the mask is empty.
BackpackCutout maskedCutout(const cv::Mat& bgr, const cv::Mat& mask, const std::string& name, const std::string& what) {
  const cv::Rect box = cv::boundingRect(mask);
  if (box.area() == 0) throw std::runtime_error(what + ": nothing was cut out");
  BackpackCutout c;
  c.name = c.photo = name;
  cv::cvtColor(bgr(box), c.rgb, cv::COLOR_BGR2RGB);
  c.mask = mask(box).clone();
  return c;
}

}  // namespace

BackpackCutout photoCutout(const std::string& path) {
  const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (bgr.empty()) throw std::runtime_error(path + ": cannot read the photo");
  const int mx = std::max(1, bgr.cols / 20), my = std::max(1, bgr.rows / 20);
  const cv::Mat mask = grabCutMask(bgr, cv::Rect(mx, my, bgr.cols - 2 * mx, bgr.rows - 2 * my));
  return maskedCutout(bgr, mask, photoStem(path), path);
}

std::vector<BackpackCutout> loadTinyCutouts(const std::string& boxes_csv, int modulus, bool unseen, int min_side) {
  constexpr int kUp = 4, kPad = 2;  // upscale, and replicated border in photo pixels
  std::ifstream in(boxes_csv);
  if (!in) throw std::runtime_error(boxes_csv + ": cannot read the tiny photos' boxes");
  const fs::path dir = fs::path(boxes_csv).parent_path();
  std::string line;
  std::getline(in, line);  // header
  std::vector<BackpackCutout> out;
  for (int row = 2; std::getline(in, line); ++row) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string t; std::getline(ss, t, ',');) f.push_back(t);
    const std::string where = boxes_csv + ":" + std::to_string(row) + ": ";
    int v[4];
    try {
      if (f.size() != 5) throw std::invalid_argument("fields");
      for (int k = 0; k < 4; ++k) v[k] = std::stoi(f[1 + k]);
    } catch (const std::exception&) {
      throw std::runtime_error(where + "expected image,x_min,y_min,x_max,y_max");
    }
    if (tinyImageUnseen(f[0], modulus) != unseen) continue;
    const cv::Rect box(v[0], v[1], v[2] - v[0] + 1, v[3] - v[1] + 1);
    if (box.width < min_side || box.height < min_side) continue;
    const std::string path = (dir / f[0]).string();
    const cv::Mat small = cv::imread(path, cv::IMREAD_COLOR);
    if (small.empty()) throw std::runtime_error(path + ": cannot read the photo");
    cv::Mat padded, bgr;
    cv::copyMakeBorder(small, padded, kPad, kPad, kPad, kPad, cv::BORDER_REPLICATE);
    cv::resize(padded, bgr, padded.size() * kUp, 0, 0, cv::INTER_CUBIC);
    const cv::Rect rect((box.x + kPad) * kUp, (box.y + kPad) * kUp, box.width * kUp, box.height * kUp);
    const cv::Mat mask = grabCutMask(bgr, rect);
    // GrabCut finds little in some photos (a bag the colour of its surroundings): not a backpack's shape.
    if (cv::countNonZero(mask) < rect.area() / 4) continue;
    out.push_back(maskedCutout(bgr, mask, photoStem(path), path));
    out.back().resolution = kUp;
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
