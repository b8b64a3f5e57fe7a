#include "rgbd/evaluation/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "rgbd/compression.hpp"

namespace rgbd {

namespace {

const char* const kTableau10[] = {"#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f",
                                  "#edc948", "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac"};

std::string fmt(double v, int decimals = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// A row's base name: "multi-scale (paper)" -> "multi-scale".
std::string baseName(const std::string& row) {
  const size_t p = row.find(" (");
  return p == std::string::npos ? row : row.substr(0, p);
}

bool dashed(const Table1& t, const std::string& row) {
  const auto it = t.mode.find(row);
  return it != t.mode.end() && !it->second.empty() && it->second != "fast";
}

// Background colour of a Table 1 cell: white (0) to green (1).
std::string cellColour(double v) {
  v = std::clamp(v, 0.0, 1.0);
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(255 - 120 * v), 255, static_cast<int>(255 - 120 * v));
  return buf;
}

std::string legend(const Table1& t, const std::vector<size_t>& colours, size_t i, double x, double y,
                   const std::string& text) {
  std::ostringstream o;
  o << "<line x1='" << x << "' y1='" << y - 4 << "' x2='" << x + 22 << "' y2='" << y - 4 << "' stroke='"
    << rowColourHex(colours[i]) << "' stroke-width='6'" << (dashed(t, t.methods[i]) ? " stroke-dasharray='5,3'" : "")
    << "/><text x='" << x + 28 << "' y='" << y << "'>" << htmlEscape(text) << "</text>";
  return o.str();
}

// Background colour of a false-positive cell: white (0) to red (1).
std::string fpColour(double v) {
  v = std::clamp(v, 0.0, 1.0);
  char buf[16];
  std::snprintf(buf, sizeof buf, "#ff%02x%02x", static_cast<int>(255 - 150 * v), static_cast<int>(255 - 150 * v));
  return buf;
}

using Values = std::map<std::string, std::map<std::string, double>>;

// A cell is "-" when its value is NaN or, with `needs_labels`, its sequence has no labelled frame.
std::string table(const Table1& t, const Values& values, const std::string& last_name,
                  const std::map<std::string, double>* last, bool needs_labels = true,
                  std::string (*colour)(double) = cellColour) {
  auto cell = [&](double v, const char* cls, const char* why) {
    if (std::isnan(v)) return std::string("<td class='na' title='") + why + "'>-</td>";
    return std::string("<td") + cls + " style='background:" + colour(v) + "'>" + fmt(v) + "</td>";
  };
  std::ostringstream o;
  o << "<table><tr><th>method</th>";
  for (const std::string& s : t.sequences) o << "<th>" << htmlEscape(s) << "</th>";
  if (last) o << "<th>" << htmlEscape(last_name) << "</th>";
  o << "</tr>\n";
  for (const std::string& m : t.methods) {
    o << "<tr><th class='row'>" << htmlEscape(m) << "</th>";
    for (const std::string& s : t.sequences) {
      const bool na = needs_labels && t.labelled_frames.at(s) == 0;
      o << cell(na ? NAN : values.at(m).at(s), "", needs_labels ? "no labelled frame" : "no frame without a label");
    }
    if (last) o << cell(last->at(m), " class='mean'", "no frame without a label");
    o << "</tr>\n";
  }
  o << "</table>\n";
  return o.str();
}

// False positives per frame without a label, per row and sequence (NaN: no such frame), and over all.
Values fpPerNegativeFrame(const Table1& t, std::map<std::string, double>& all) {
  Values v;
  auto value = [](const OutcomeCounts& c) { return c.falsePositivesPerNegativeFrame().value_or(NAN); };
  for (const std::string& m : t.methods) {
    for (const std::string& s : t.sequences) v[m][s] = value(t.outcomesOf(m, s));
    all[m] = value(t.outcomesAll(m));
  }
  return v;
}

std::string outcomesTable(const Table1& t) {
  std::ostringstream o;
  o << "<table><tr><th>method</th><th>found</th><th>false positive</th><th>missed</th><th>correct rejection</th>"
       "<th>frames without a label</th><th>false positives on them</th><th>per frame without a label</th></tr>\n";
  for (const std::string& m : t.methods) {
    const OutcomeCounts c = t.outcomesAll(m);
    const std::optional<double> fp = c.falsePositivesPerNegativeFrame();
    o << "<tr><th class='row'>" << htmlEscape(m) << "</th><td>" << c.found << "</td><td>" << c.false_positive
      << "</td><td>" << c.missed << "</td><td>" << c.correct_rejection << "</td><td>" << c.negative_frames
      << "</td><td>" << c.negative_false_positives << "</td>"
      << (fp ? "<td style='background:" + fpColour(*fp) + "'>" + fmt(*fp) + "</td>" : "<td class='na'>-</td>")
      << "</tr>\n";
  }
  o << "</table>\n";
  return o.str();
}

}  // namespace

std::string rowColourHex(size_t i) {
  if (i < 10) return kTableau10[i];
  const cv::Scalar c = rowColourRgb(i);
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(c[0]), static_cast<int>(c[1]), static_cast<int>(c[2]));
  return buf;
}

cv::Scalar rowColourRgb(size_t i) {
  if (i < 10) {
    unsigned r = 0, g = 0, b = 0;
    std::sscanf(kTableau10[i] + 1, "%2x%2x%2x", &r, &g, &b);
    return {static_cast<double>(r), static_cast<double>(g), static_cast<double>(b)};
  }
  // HSV with the golden angle between hues, s = 0.65, v = 0.85.
  const double h = std::fmod(i * 137.508, 360.0) / 60.0, s = 0.65, v = 0.85 * 255;
  const double c = v * s, x = c * (1 - std::fabs(std::fmod(h, 2.0) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0: r = c, g = x; break;
    case 1: r = x, g = c; break;
    case 2: g = c, b = x; break;
    case 3: g = x, b = c; break;
    case 4: r = x, b = c; break;
    default: r = c, b = x; break;
  }
  return {std::round(r + m), std::round(g + m), std::round(b + m)};
}

std::vector<size_t> rowColourIndices(const std::vector<std::string>& rows) {
  std::map<std::string, size_t> seen;
  std::vector<size_t> out;
  for (const std::string& r : rows) {
    const auto it = seen.emplace(baseName(r), seen.size()).first;
    out.push_back(it->second);
  }
  return out;
}

std::string htmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string table1BarChartSvg(const Table1& t) {
  const size_t rows = t.methods.size(), groups = t.sequences.size() + 1;
  const std::vector<size_t> colours = rowColourIndices(t.methods);
  const double bw = rows <= 8 ? 8 : 6, gw = rows * bw + 14, left = 46, plot_h = 260;
  const double plot_w = std::max(groups * gw, 200.0);
  const double width = std::max(left + plot_w + 20, 640.0);
  const size_t per_line = std::max<size_t>(1, static_cast<size_t>((width - left) / 200));
  const double legend_h = 20.0 * ((rows + per_line - 1) / per_line) + 6, top = legend_h + 10;
  const double height = top + plot_h + 100;
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height << "' viewBox='0 0 "
    << width << " " << height << "' font-family='sans-serif' font-size='12'>\n";
  for (size_t i = 0; i < rows; ++i)
    o << legend(t, colours, i, left + 200.0 * (i % per_line), 16 + 20.0 * (i / per_line), t.methods[i]);
  o << "\n";
  for (int k = 0; k <= 4; ++k) {
    const double y = top + plot_h * (1 - k / 4.0);
    o << "<line x1='" << left << "' y1='" << y << "' x2='" << left + plot_w << "' y2='" << y << "' stroke='"
      << (k == 0 ? "#000" : "#ddd") << "'/><text x='" << left - 6 << "' y='" << y + 4 << "' text-anchor='end'>"
      << fmt(k / 4.0) << "</text>";
  }
  o << "<text x='12' y='" << top + plot_h / 2 << "' transform='rotate(-90 12 " << top + plot_h / 2
    << ")' text-anchor='middle'>fraction of frames correct</text>\n";
  for (size_t g = 0; g < groups; ++g) {
    const bool mean = g + 1 == groups;
    const std::string seq = mean ? "mean" : t.sequences[g];
    const double x0 = left + g * gw + 7;
    if (mean) o << "<rect x='" << x0 - 6 << "' y='" << top << "' width='" << gw - 2 << "' height='" << plot_h << "' fill='#f3f3f3'/>";
    for (size_t i = 0; i < rows; ++i) {
      const std::string& m = t.methods[i];
      const double v = mean ? t.meanFraction(m) : t.fraction.at(m).at(seq);
      const double h = std::clamp(v, 0.0, 1.0) * plot_h;
      o << "<rect x='" << x0 + i * bw << "' y='" << top + plot_h - h << "' width='" << bw - 1 << "' height='" << h
        << "' fill='" << rowColourHex(colours[i]) << "'" << (dashed(t, m) ? " fill-opacity='0.55' stroke='" + rowColourHex(colours[i]) + "'" : "")
        << "><title>" << htmlEscape(m + " " + seq + ": " + fmt(v, 3)) << "</title></rect>";
    }
    const double lx = x0 + rows * bw / 2, ly = top + plot_h + 12;
    o << "<text x='" << lx << "' y='" << ly << "' text-anchor='end' transform='rotate(-40 " << lx << " " << ly << ")'"
      << (mean ? " font-weight='bold'" : "") << ">" << htmlEscape(seq)
      << (!mean && t.labelled_frames.at(seq) == 0 ? " (no labels)" : "") << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

std::string prCurvesSvg(const Table1& t) {
  const std::vector<size_t> colours = rowColourIndices(t.methods);
  const double left = 56, top = 16, pw = 380, ph = 320, legend_x = left + pw + 30;
  const double width = legend_x + 360, height = std::max(top + ph + 50, 30.0 + 20 * t.methods.size());
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height << "' viewBox='0 0 "
    << width << " " << height << "' font-family='sans-serif' font-size='12'>\n";
  for (int k = 0; k <= 4; ++k) {
    const double f = k / 4.0, x = left + pw * f, y = top + ph * (1 - f);
    o << "<line x1='" << left << "' y1='" << y << "' x2='" << left + pw << "' y2='" << y << "' stroke='#ddd'/>"
      << "<line x1='" << x << "' y1='" << top << "' x2='" << x << "' y2='" << top + ph << "' stroke='#ddd'/>"
      << "<text x='" << left - 6 << "' y='" << y + 4 << "' text-anchor='end'>" << fmt(f) << "</text>"
      << "<text x='" << x << "' y='" << top + ph + 16 << "' text-anchor='middle'>" << fmt(f) << "</text>\n";
  }
  o << "<rect x='" << left << "' y='" << top << "' width='" << pw << "' height='" << ph
    << "' fill='none' stroke='#000'/><text x='" << left + pw / 2 << "' y='" << top + ph + 36
    << "' text-anchor='middle'>recall</text><text x='14' y='" << top + ph / 2 << "' transform='rotate(-90 14 "
    << top + ph / 2 << ")' text-anchor='middle'>precision (interpolated)</text>\n";
  for (size_t i = 0; i < t.methods.size(); ++i) {
    const std::string& m = t.methods[i];
    const PrCurve& c = t.voc_pr.at(m);
    std::vector<double> p = c.precision;
    for (size_t k = p.size(); k-- > 1;) p[k - 1] = std::max(p[k - 1], p[k]);
    // The step line whose area is the AP: at each recall step, across at the interpolated precision.
    std::ostringstream pts;
    double prev_r = 0;
    bool any = false;
    for (size_t k = 0; k < c.recall.size(); ++k) {
      if (c.recall[k] <= prev_r) continue;
      const double y = top + ph * (1 - p[k]);
      pts << left + pw * prev_r << "," << y << " " << left + pw * c.recall[k] << "," << y << " ";
      prev_r = c.recall[k];
      any = true;
    }
    if (any) {
      pts << left + pw * prev_r << "," << top + ph;
      o << "<polyline fill='none' stroke-width='2' stroke='" << rowColourHex(colours[i]) << "'"
        << (dashed(t, m) ? " stroke-dasharray='6,3'" : "") << " points='" << pts.str() << "'><title>"
        << htmlEscape(m) << "</title></polyline>\n";
    }
    o << legend(t, colours, i, legend_x, top + 12 + 20.0 * i,
                m + "  AP " + fmt(t.voc_ap_all.at(m), 3) + (any ? "" : " (no true hypothesis)"));
    o << "\n";
  }
  o << "</svg>\n";
  return o.str();
}

std::string htmlReport(const Table1& t, const std::vector<ExampleFrame>& examples, const std::string& title,
                       const std::string& notes) {
  std::map<std::string, double> means;
  for (const std::string& m : t.methods) means[m] = t.meanFraction(m);
  std::map<std::string, double> fp_all;
  const Values fp = fpPerNegativeFrame(t, fp_all);
  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'><title>" << htmlEscape(title)
       << "</title>\n<style>\n"
          "body{font-family:sans-serif;margin:20px;color:#222;max-width:1400px}\n"
          "table{border-collapse:collapse;margin:8px 0 18px;font-size:13px}\n"
          "th,td{border:1px solid #bbb;padding:3px 6px;text-align:right}\n"
          "th{background:#eee}th.row{text-align:left;white-space:nowrap}td.na{color:#999;text-align:center}\n"
          "td.mean{font-weight:bold}.scroll{overflow-x:auto}\n"
          "figure{display:inline-block;margin:6px;vertical-align:top;width:480px}\n"
          "figure img{width:480px;border:1px solid #888}figcaption{font-size:12px}\n"
          "</style></head><body>\n<h1>"
       << htmlEscape(title) << "</h1>\n<div>" << notes << "</div>\n"
       << "<h2>Table 1: fraction of labelled frames with a correct detection</h2>\n"
          "<p>A frame is correct when the centre of the method's best detection lies inside a labelled box "
          "(ARL-TN-0474 section 4). The mean is over the sequences with labelled frames.</p>\n<div class='scroll'>"
       << table(t, t.fraction, "mean", &means) << table1BarChartSvg(t) << "</div>\n"
       << "<h2>False positives per frame without a label</h2>\n"
          "<p>Frames of a sequence with labels.csv and no labelled box there, on which the method reported a "
          "best detection, over those frames (&ldquo;-&rdquo;: no such frame). Then the outcome of the best "
          "detection on every scored frame: found (centre inside a labelled box), false positive (outside "
          "every labelled box), missed (a labelled frame without a detection), correct rejection.</p>\n"
          "<div class='scroll'>"
       << table(t, fp, "all", &fp_all, false, fpColour) << outcomesTable(t) << "</div>\n"
       << "<h2>Average precision, PASCAL VOC (IoU &ge; " << fmt(t.voc_iou) << ")</h2>\n"
       << "<p>Every hypothesis a method kept after non-maximum suppression, best score first; a hypothesis is "
          "true when it overlaps an unclaimed labelled box by IoU &ge; "
       << fmt(t.voc_iou) << " (all-point interpolation). Pooled over all sequences: " << t.voc_positives
       << " labelled boxes. Frames without a box in a labelled sequence count their hypotheses as false.</p>\n"
       << "<div class='scroll'>" << table(t, t.voc_ap, "all", &t.voc_ap_all) << prCurvesSvg(t) << "</div>\n"
       << "<h2>Average precision, centre criterion, per sequence</h2>\n<div class='scroll'>"
       << table(t, t.ap, "", nullptr) << "</div>\n";
  if (!examples.empty()) {
    page << "<h2>Example frames</h2>\n<p>Labelled boxes white; each method's best detection in its colour "
            "(the row colours above), its centre as a dot.</p>\n";
    for (const ExampleFrame& e : examples) {
      page << "<figure>";
      const std::string img = "<img alt='" + htmlEscape(e.sequence + " " + e.frame) + "' src='data:" + e.mime +
                              ";base64," + base64Encode(e.image) + "'>";
      page << (e.link.empty() ? img : "<a href='" + htmlEscape(e.link) + "'>" + img + "</a>");
      page << "<figcaption><b>" << htmlEscape(e.sequence) << "</b> " << htmlEscape(e.frame)
           << (e.mode.empty() ? "" : " [" + htmlEscape(e.mode) + "]") << ": " << htmlEscape(e.caption)
           << "</figcaption></figure>\n";
    }
  }
  page << "</body></html>\n";
  return page.str();
}

}  // namespace rgbd
