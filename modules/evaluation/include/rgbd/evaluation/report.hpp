#pragma once
// Table 1 as one self-contained HTML page: the tables, a bar chart of Table 1
// and the pooled PASCAL VOC precision/recall curves as inline SVG drawn here,
// and example frames embedded as data: URIs. No script, no download.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "rgbd/evaluation/table1.hpp"

namespace rgbd {

/// Colour of row i: Tableau 10, then hues 137.5 degrees apart (any number of rows).
/// "#rrggbb" and as an RGB cv::Scalar (the project's images are RGB).
std::string rowColourHex(size_t i);
cv::Scalar rowColourRgb(size_t i);
/// The row's colour index: rows that differ only by a " (mode)" suffix share one.
std::vector<size_t> rowColourIndices(const std::vector<std::string>& rows);

std::string htmlEscape(const std::string& s);

/// Grouped bars: one group per sequence (plus the mean), one bar per row.
std::string table1BarChartSvg(const Table1& t);
/// Pooled VOC precision (y) over recall (x), one curve per row, AP in the legend.
std::string prCurvesSvg(const Table1& t);

struct ExampleFrame {
  std::string sequence, mode, frame, caption;
  std::string mime = "image/jpeg";
  std::vector<unsigned char> image;  ///< encoded bytes, embedded
  std::string link;                  ///< optional relative link (e.g. the full --draw PNG)
};

/// The whole page. `notes` is HTML put under the title (what was run).
std::string htmlReport(const Table1& t, const std::vector<ExampleFrame>& examples, const std::string& title,
                       const std::string& notes);

}  // namespace rgbd
