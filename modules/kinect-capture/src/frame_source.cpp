#include <filesystem>
#include <map>
#include <mutex>

#include "rgbd/capture/sources.hpp"

namespace rgbd::capture {
namespace fs = std::filesystem;
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t end = s.find(sep, start);
    out.push_back(s.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::vector<FileListSource::Item> pairItems(const std::string& rest, const std::string& scheme) {
  std::vector<FileListSource::Item> items;
  for (const std::string& pair : split(rest, ';')) {
    const auto parts = split(pair, ',');
    if (parts.size() != 2 || parts[0].empty() || parts[1].empty())
      throw SourceError(scheme + ":" + rest + ": expected COLOR,DEPTH[;COLOR,DEPTH...]");
    items.push_back({parts[0], parts[1], 0});
  }
  return items;
}

std::map<std::string, SourceFactory>& registry() {
  static std::map<std::string, SourceFactory> r = {
      {"synthetic", makeSyntheticSource},
      {"openni2", [](const std::string& rest, const SourceOptions& o) -> std::unique_ptr<FrameSource> {
         return std::make_unique<OpenNI2Source>(rest, o);
       }},
      {"oni", [](const std::string& rest, const SourceOptions& o) -> std::unique_ptr<FrameSource> {
         if (!fs::is_regular_file(rest)) throw SourceError("oni:" + rest + ": no such file");
         return std::make_unique<OpenNI2Source>(rest, o);
       }},
      {"freenect", [](const std::string& rest, const SourceOptions& o) -> std::unique_ptr<FrameSource> {
         int index = 0;
         try {
           index = rest.empty() ? 0 : std::stoi(rest);
         } catch (const std::exception&) {
           throw SourceError("freenect:" + rest + ": the device index must be a number");
         }
         return std::make_unique<FreenectSource>(index, o);
       }},
      {"tum", [](const std::string& rest, const SourceOptions& o) -> std::unique_ptr<FrameSource> {
         return std::make_unique<SequenceSource>(rest, o);
       }},
      {"pcd", [](const std::string& rest, const SourceOptions& o) -> std::unique_ptr<FrameSource> {
         return std::make_unique<FileListSource>(FileListSource::Kind::kPcd, pcdItems(split(rest, ',')), o);
       }},
      {"pair", [](const std::string& rest, const SourceOptions& o) -> std::unique_ptr<FrameSource> {
         return std::make_unique<FileListSource>(FileListSource::Kind::kImagePair, pairItems(rest, "pair"), o);
       }},
      {"pairs", [](const std::string& rest, const SourceOptions& o) -> std::unique_ptr<FrameSource> {
         return std::make_unique<FileListSource>(FileListSource::Kind::kImagePair, findImagePairs(rest), o);
       }},
      {"nyu", [](const std::string& rest, const SourceOptions& o) -> std::unique_ptr<FrameSource> {
         SourceOptions n = o;
         if (!o.camera_given) {  // the NYU Depth v2 colour camera (README of the shared data)
           n.camera.fx = 518.86;
           n.camera.fy = 519.47;
           n.camera.cx = 325.58;
           n.camera.cy = 253.74;
         }
         return std::make_unique<FileListSource>(FileListSource::Kind::kNyu, pairItems(rest, "nyu"), n);
       }},
  };
  return r;
}

std::mutex& registryMutex() {
  static std::mutex m;
  return m;
}

}  // namespace

void registerSourceScheme(const std::string& scheme, SourceFactory factory) {
  std::lock_guard<std::mutex> lock(registryMutex());
  registry()[scheme] = std::move(factory);
}

std::vector<std::string> sourceSchemes() {
  std::lock_guard<std::mutex> lock(registryMutex());
  std::vector<std::string> out;
  for (const auto& [k, v] : registry()) out.push_back(k);
  return out;
}

std::unique_ptr<FrameSource> openSource(const SourceOptions& options) {
  const std::string& uri = options.uri;
  if (uri.empty()) throw SourceError("no source given (e.g. openni2:, oni:FILE, tum:DIR, pcd:FILE)");
  std::string scheme, rest;
  const size_t colon = uri.find(':');
  // Bare paths: pick the scheme from what the path is.
  if (colon == std::string::npos || colon == 1 /* C:\ */ || uri[0] == '/' || uri[0] == '.') {
    if (endsWith(uri, ".oni")) {
      scheme = "oni";
    } else if (endsWith(uri, ".pcd")) {
      scheme = "pcd";
    } else if (fs::is_directory(uri) && fs::exists(fs::path(uri) / "rgb.txt")) {
      scheme = "tum";
    } else if (fs::is_directory(uri)) {
      scheme = "pairs";
    } else if (!fs::exists(uri)) {
      throw SourceError("source '" + uri + "' is neither a known scheme nor an existing file or folder");
    } else {
      throw SourceError("source '" + uri + "': cannot tell its kind; use a scheme (" + "pcd:, oni:, tum:, pair:)");
    }
    rest = uri;
  } else {
    scheme = uri.substr(0, colon);
    rest = uri.substr(colon + 1);
  }
  SourceFactory factory;
  {
    std::lock_guard<std::mutex> lock(registryMutex());
    auto it = registry().find(scheme);
    if (it == registry().end()) {
      std::string known;
      for (const auto& [k, v] : registry()) known += (known.empty() ? "" : ", ") + k;
      throw SourceError("unknown source scheme '" + scheme + "' (known: " + known + ")");
    }
    factory = it->second;
  }
  return factory(rest, options);
}

}  // namespace rgbd::capture
