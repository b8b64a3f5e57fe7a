#include "rgbd/hog_detector/prototype.hpp"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "rgbd/hog_detector/hog.hpp"

namespace rgbd {

std::string prototypeProblem(const Prototype& p) {
  const std::string who = "prototype '" + p.name + "'";
  if (p.image.empty()) return who + " has no image";
  if (p.image.type() != CV_8UC3) return who + " is not an 8-bit colour image";
  if (p.image.cols < hog::kBlockSize || p.image.rows < hog::kBlockSize)
    return who + " is " + std::to_string(p.image.cols) + "x" + std::to_string(p.image.rows) +
           " pixels, smaller than one 16x16 HOG block";
  if (!p.mask.empty()) {
    if (p.mask.type() != CV_8UC1 || p.mask.size() != p.image.size())
      return who + ": mask must be 8-bit single-channel of the image's size";
    if (cv::countNonZero(p.mask) == 0) return who + ": mask is empty";
  }
  return "";
}

Prototype loadPrototype(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw std::runtime_error("prototype '" + path + "' does not exist or is not a file");
  const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (raw.empty()) throw std::runtime_error("prototype '" + path + "' is not a readable image");
  Prototype p;
  p.name = path;
  cv::Mat eight = raw;
  if (raw.depth() == CV_16U) raw.convertTo(eight, CV_8U, 1.0 / 257.0);
  else if (raw.depth() != CV_8U) throw std::runtime_error("prototype '" + path + "' is not an 8- or 16-bit image");
  switch (eight.channels()) {
    case 1: cv::cvtColor(eight, p.image, cv::COLOR_GRAY2RGB); break;
    case 3: cv::cvtColor(eight, p.image, cv::COLOR_BGR2RGB); break;
    case 4: {
      cv::cvtColor(eight, p.image, cv::COLOR_BGRA2RGB);
      cv::Mat alpha;
      cv::extractChannel(eight, alpha, 3);
      p.mask = alpha > 0;
      if (static_cast<size_t>(cv::countNonZero(p.mask)) == p.mask.total()) p.mask.release();  // opaque: no mask
      break;
    }
    default: throw std::runtime_error("prototype '" + path + "' has an unsupported channel count");
  }
  const std::string problem = prototypeProblem(p);
  if (!problem.empty()) throw std::runtime_error(problem);
  return p;
}

}  // namespace rgbd
