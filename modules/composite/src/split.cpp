#include "rgbd/composite/split.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <stdexcept>

namespace rgbd::composite {

namespace fs = std::filesystem;

namespace {

// "C,D" or "C,D;C,D;..." (pairs of one background) with each file resolved against the data dir.
std::string uriOf(const std::string& path, const fs::path& data_dir) {
  if (path.find(',') != std::string::npos) {
    std::string pairs;
    bool nyu = false;
    for (size_t start = 0; start <= path.size();) {
      const size_t end = std::min(path.find(';', start), path.size());
      const std::string pair = path.substr(start, end - start);
      const size_t comma = pair.find(',');
      if (comma == std::string::npos) throw std::runtime_error("'" + pair + "' is not COLOR,DEPTH");
      const std::string a = (data_dir / pair.substr(0, comma)).string();
      nyu = fs::path(a).extension() == ".ppm";
      pairs += (pairs.empty() ? "" : ";") + a + "," + (data_dir / pair.substr(comma + 1)).string();
      start = end + 1;
    }
    return (nyu ? "nyu:" : "pair:") + pairs;
  }
  const fs::path p = data_dir / path;
  if (p.extension() == ".pcd") return "pcd:" + p.string();
  return "pairs:" + p.string();  // a folder of *_rgb / *_depth pairs
}

Background background(const YAML::Node& node, const fs::path& data_dir, const std::string& where) {
  Background b;
  if (node.IsScalar()) {
    b.path = node.as<std::string>();
  } else if (node.IsMap() && node["path"]) {
    if (node["path"].IsSequence()) {
      for (const auto& pair : node["path"]) b.path += (b.path.empty() ? "" : ";") + pair.as<std::string>();
    } else {
      b.path = node["path"].as<std::string>();
    }
    if (node["name"]) b.name = node["name"].as<std::string>();
    if (node["depth_units_per_metre"]) b.depth_units_per_metre = node["depth_units_per_metre"].as<double>();
    if (node["fx"]) {
      if (!node["fy"] || !node["cx"] || !node["cy"]) throw std::runtime_error(where + ": fx needs fy, cx and cy");
      CameraModel cam;
      cam.fx = node["fx"].as<double>();
      cam.fy = node["fy"].as<double>();
      cam.cx = node["cx"].as<double>();
      cam.cy = node["cy"].as<double>();
      if (!(cam.fx > 0) || !(cam.fy > 0)) throw std::runtime_error(where + ": fx and fy must be positive");
      b.camera = cam;
    }
    if (node["scale"]) b.scale = node["scale"].as<double>();
    if (!(b.scale > 0 && b.scale <= 1)) throw std::runtime_error(where + ": scale must be in (0, 1]");
    if (node["negatives"]) {
      if (node["negatives"].as<std::string>() != "all") throw std::runtime_error(where + ": negatives is 'all' or absent");
      b.all_negatives = true;
    }
  } else {
    throw std::runtime_error(where + ": a background is a path or {path, name, depth_units_per_metre, fx, fy, cx, cy, "
                                     "scale, negatives}");
  }
  if (b.name.empty()) b.name = fs::path(b.path.substr(0, b.path.find(','))).stem().string();
  b.uri = uriOf(b.path, data_dir);
  return b;
}

std::vector<Background> backgrounds(const YAML::Node& list, const fs::path& data_dir, const std::string& where) {
  if (!list || !list.IsSequence()) throw std::runtime_error(where + " is missing or not a list");
  std::vector<Background> out;
  for (const auto& n : list) out.push_back(background(n, data_dir, where));
  return out;
}

}  // namespace

SplitConfig loadSplitConfig(const std::string& yaml_path, const std::string& data_dir_override) {
  if (!fs::is_regular_file(yaml_path)) throw std::runtime_error(yaml_path + ": no such file");
  SplitConfig c;
  try {
    const YAML::Node root = YAML::LoadFile(yaml_path);
    const fs::path project_root = fs::absolute(yaml_path).parent_path().parent_path();
    if (!data_dir_override.empty()) {
      c.data_dir = data_dir_override;
    } else {
      if (!root["data_dir"]) throw std::runtime_error("data_dir is missing");
      c.data_dir = (project_root / root["data_dir"].as<std::string>()).lexically_normal().string();
    }
    const fs::path data(c.data_dir);
    const YAML::Node bp = root["backpacks"];
    if (!bp || !bp["instances"] || !bp["unseen_photos"]) throw std::runtime_error("backpacks: {instances, unseen_photos} missing");
    c.instances_csv = (data / bp["instances"].as<std::string>()).string();
    for (const auto& p : bp["unseen_photos"]) c.unseen_photos.insert(p.as<std::string>());
    for (const auto& p : bp["excluded_photos"]) c.excluded_photos.insert(p.as<std::string>());
    const YAML::Node tiny = root["tiny"];
    if (!tiny || !tiny["boxes"] || !tiny["unseen_modulus"]) throw std::runtime_error("tiny: {boxes, unseen_modulus} missing");
    c.tiny_boxes_csv = (data / tiny["boxes"].as<std::string>()).string();
    c.tiny_unseen_modulus = tiny["unseen_modulus"].as<int>();
    if (c.tiny_unseen_modulus < 2) throw std::runtime_error("tiny.unseen_modulus must be >= 2");
    if (tiny["min_side"]) c.tiny_min_side = tiny["min_side"].as<int>();
    if (c.tiny_min_side < 1 || c.tiny_min_side > 32) throw std::runtime_error("tiny.min_side must be in 1..32");
    if (const YAML::Node novel = root["novel"]; novel && novel["unseen_prototypes"])
      for (const auto& p : novel["unseen_prototypes"]) c.unseen_prototypes.push_back((data / p.as<std::string>()).string());
    c.train = backgrounds(root["backgrounds"]["train"], data, "backgrounds.train");
    c.unseen = backgrounds(root["backgrounds"]["unseen"], data, "backgrounds.unseen");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(yaml_path + ": " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(yaml_path + ": " + e.what());
  }
  std::set<std::string> names, paths;
  for (const auto* list : {&c.train, &c.unseen})
    for (const auto& b : *list) {
      if (!paths.insert(b.path).second) throw std::runtime_error(yaml_path + ": " + b.path + " is listed twice");
      if (!names.insert(b.name).second) throw std::runtime_error(yaml_path + ": two backgrounds named " + b.name);
    }
  return c;
}

bool tinyImageUnseen(const std::string& image, int modulus) {
  const std::string stem = fs::path(image).stem().string();
  const size_t us = stem.rfind('_');
  if (us == std::string::npos || us + 1 >= stem.size() || modulus < 1)
    throw std::invalid_argument(image + ": no _<n> index in the name");
  const std::string digits = stem.substr(us + 1);
  if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos)
    throw std::invalid_argument(image + ": no _<n> index in the name");
  const long n = std::stol(digits);
  return n % modulus == 0;
}

}  // namespace rgbd::composite
