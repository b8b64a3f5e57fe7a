#pragma once
// Table 1 split by what makes a labelled object hard: its distance (bands under 2 m, 2-3 m, over
// 3 m) and its darkness. The distance of a labelled object is the median valid depth of the
// middle half of its box (the box's border is mostly what is behind it); its lightness the median
// CIE L* (0-100) of the same pixels.
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "rgbd/evaluation/table1.hpp"
#include "rgbd/frame_codec.hpp"

namespace rgbd {

struct LabelAppearance {
  double distance_m = -1;  ///< < 0: no valid depth in the box's middle
  double lightness = -1;   ///< median L*, 0-100
};

/// Measures a labelled box of a frame (colour RGB, depth mm); a box outside the frame gives -1s.
LabelAppearance measureLabel(const RgbdFrame& frame, const cv::Rect& label);

struct BandEdges {
  double near_m = 2.0;          ///< under: the "< 2 m" band
  double far_m = 3.0;           ///< over: the "> 3 m" band
  double dark_lightness = 20;   ///< median L* under this: a dark object (a quarter of the composites)
};

struct BandCounts {
  int labelled = 0, found = 0;
};

/// The band names, in table order: "< 2 m", "2-3 m", "> 3 m", "no depth", "dark".
std::vector<std::string> bandNames(const BandEdges& edges);

/// Per method, per band: the labelled frames and how many of them were found (FrameOutcome kFound),
/// from the table's frame records and each labelled frame's appearance keyed by (sequence, frame).
using FrameAppearances = std::map<std::pair<std::string, int>, LabelAppearance>;
std::map<std::string, std::map<std::string, BandCounts>> bandTable(const Table1& table,
                                                                 const FrameAppearances& appearance,
                                                                 const BandEdges& edges);

/// labels.csv: sequence,frame,distance_m,lightness, one line per labelled frame (-1: not measured).
std::string appearanceCsv(const FrameAppearances& appearance);

/// {"edges": {...}, "methods": {m: {band: {"labelled", "found", "fraction" (null when none)}}}}
nlohmann::json bandJson(const std::map<std::string, std::map<std::string, BandCounts>>& bands,
                        const std::vector<std::string>& methods, const BandEdges& edges);
/// A Markdown table: one row per method, found / labelled per band.
std::string bandMarkdown(const std::map<std::string, std::map<std::string, BandCounts>>& bands,
                         const std::vector<std::string>& methods, const BandEdges& edges);

}  // namespace rgbd
