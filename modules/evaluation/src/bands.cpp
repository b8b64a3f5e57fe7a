#include "rgbd/evaluation/bands.hpp"

#include <algorithm>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace rgbd {

namespace {

double median(std::vector<double>& v) {
  if (v.empty()) return -1;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  return v[mid];
}

std::string edgeText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

LabelAppearance measureLabel(const RgbdFrame& frame, const cv::Rect& label) {
  LabelAppearance a;
  const cv::Rect inner(label.x + label.width / 4, label.y + label.height / 4, std::max(1, label.width / 2),
                       std::max(1, label.height / 2));
  const cv::Rect box = inner & cv::Rect(0, 0, frame.color.cols, frame.color.rows);
  if (box.empty()) return a;
  std::vector<double> depth, light;
  if (!frame.depth.empty() && frame.depth.size() == frame.color.size())
    for (int y = box.y; y < box.br().y; ++y)
      for (int x = box.x; x < box.br().x; ++x)
        if (const uint16_t mm = frame.depth.at<uint16_t>(y, x)) depth.push_back(mm / 1000.0);
  cv::Mat lab;
  cv::cvtColor(frame.color(box), lab, frame.color.channels() == 3 ? cv::COLOR_RGB2Lab : cv::COLOR_GRAY2BGR);
  if (lab.channels() == 3)
    for (int y = 0; y < lab.rows; ++y)
      for (int x = 0; x < lab.cols; ++x) light.push_back(lab.at<cv::Vec3b>(y, x)[0] * 100.0 / 255.0);
  a.distance_m = median(depth);
  a.lightness = median(light);
  return a;
}

std::vector<std::string> bandNames(const BandEdges& e) {
  return {"< " + edgeText(e.near_m) + " m", edgeText(e.near_m) + "-" + edgeText(e.far_m) + " m",
          "> " + edgeText(e.far_m) + " m", "no depth", "dark (L* < " + edgeText(e.dark_lightness) + ")"};
}

std::map<std::string, std::map<std::string, BandCounts>> bandTable(const Table1& table,
                                                                 const FrameAppearances& appearance,
                                                                 const BandEdges& edges) {
  const std::vector<std::string> names = bandNames(edges);
  std::map<std::string, std::map<std::string, BandCounts>> out;
  for (const std::string& m : table.methods)
    for (const std::string& b : names) out[m][b];
  for (const FrameRecord& r : table.records) {
    const auto it = appearance.find({r.sequence, r.frame});
    if (it == appearance.end()) continue;  // not a labelled frame
    const LabelAppearance& a = it->second;
    const std::string& band = a.distance_m < 0 ? names[3]
                              : a.distance_m < edges.near_m ? names[0]
                              : a.distance_m <= edges.far_m ? names[1] : names[2];
    const bool found = r.outcome == FrameOutcome::kFound;
    BandCounts& c = out[r.method][band];
    ++c.labelled;
    c.found += found;
    if (a.lightness >= 0 && a.lightness < edges.dark_lightness) {
      BandCounts& d = out[r.method][names[4]];
      ++d.labelled;
      d.found += found;
    }
  }
  return out;
}

std::string appearanceCsv(const FrameAppearances& appearance) {
  std::ostringstream o;
  o << "sequence,frame,distance_m,lightness\n";
  char buf[64];
  for (const auto& [key, a] : appearance) {
    std::snprintf(buf, sizeof buf, ",%d,%.3f,%.1f\n", key.second, a.distance_m, a.lightness);
    o << key.first << buf;
  }
  return o.str();
}

nlohmann::json bandJson(const std::map<std::string, std::map<std::string, BandCounts>>& bands,
                        const std::vector<std::string>& methods, const BandEdges& edges) {
  nlohmann::json j;
  j["edges"] = {{"near_m", edges.near_m}, {"far_m", edges.far_m}, {"dark_lightness", edges.dark_lightness}};
  j["bands"] = bandNames(edges);
  for (const std::string& m : methods) {
    const auto it = bands.find(m);
    if (it == bands.end()) continue;
    for (const auto& [band, c] : it->second) {
      nlohmann::json cell = {{"labelled", c.labelled}, {"found", c.found}, {"fraction", nullptr}};
      if (c.labelled) cell["fraction"] = static_cast<double>(c.found) / c.labelled;
      j["methods"][m][band] = cell;
    }
  }
  return j;
}

std::string bandMarkdown(const std::map<std::string, std::map<std::string, BandCounts>>& bands,
                         const std::vector<std::string>& methods, const BandEdges& edges) {
  const std::vector<std::string> names = bandNames(edges);
  std::ostringstream o;
  o << "\nFound by the labelled object's distance (median depth of its box's middle) and darkness (median L*), "
       "fraction (found / labelled frames):\n\n| method |";
  for (const std::string& b : names) o << " " << b << " |";
  o << "\n|---|";
  for (size_t i = 0; i < names.size(); ++i) o << "---|";
  o << "\n";
  for (const std::string& m : methods) {
    o << "| " << m << " |";
    const auto it = bands.find(m);
    for (const std::string& b : names) {
      const BandCounts c = it == bands.end() ? BandCounts{} : it->second.at(b);
      char cell[64];
      if (c.labelled)
        std::snprintf(cell, sizeof cell, " %.2f (%d / %d) |", static_cast<double>(c.found) / c.labelled, c.found,
                      c.labelled);
      else
        std::snprintf(cell, sizeof cell, " - |");
      o << cell;
    }
    o << "\n";
  }
  return o.str();
}

}  // namespace rgbd
