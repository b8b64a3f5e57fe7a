// The HTML report: self-contained (no script, no external reference), every
// row drawn in the bar chart and the PR plot, any number of methods coloured.
#include <gtest/gtest.h>

#include "rgbd/compression.hpp"

#include <regex>
#include <set>

#include "rgbd/evaluation/report.hpp"

namespace {

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

rgbd::Table1 table(size_t rows) {
  rgbd::Table1 t;
  t.sequences = {"seq<1>", "empty"};
  t.labelled_frames = {{"seq<1>", 4}, {"empty", 0}};
  t.frames = {{"seq<1>", 4}, {"empty", 3}};
  t.voc_positives = 4;
  for (size_t i = 0; i < rows; ++i) {
    const std::string m = "method-" + std::to_string(i) + (i % 2 ? " (paper)" : "");
    t.methods.push_back(m);
    t.mode[m] = i % 2 ? "paper" : "fast";
    t.fraction[m] = {{"seq<1>", 0.25 * (i % 5)}, {"empty", 0.0}};
    t.ap[m] = t.voc_ap[m] = t.fraction[m];
    t.voc_pr[m] = rgbd::precisionRecall({{0.9f, true}, {0.8f, i % 3 == 0}, {0.7f, false}}, 4);
    t.voc_ap_all[m] = rgbd::averagePrecision(t.voc_pr[m]);
  }
  return t;
}

TEST(Report, ColoursForAnyNumberOfRows) {
  std::set<std::string> seen;
  for (size_t i = 0; i < 40; ++i) {
    const std::string c = rgbd::rowColourHex(i);
    EXPECT_TRUE(std::regex_match(c, std::regex("#[0-9a-f]{6}"))) << c;
    seen.insert(c);
    const cv::Scalar s = rgbd::rowColourRgb(i);
    char hex[8];
    std::snprintf(hex, sizeof hex, "#%02x%02x%02x", int(s[0]), int(s[1]), int(s[2]));
    EXPECT_EQ(c, hex);
  }
  EXPECT_EQ(seen.size(), 40u);
  // Rows of one method in two modes share a colour.
  EXPECT_EQ(rgbd::rowColourIndices({"a", "b", "a (paper)", "c", "b (paper)"}), (std::vector<size_t>{0, 1, 0, 2, 1}));
}

TEST(Report, Base64AndEscape) {
  EXPECT_EQ(rgbd::base64Encode({'M', 'a', 'n'}), "TWFu");
  EXPECT_EQ(rgbd::base64Encode({'M', 'a'}), "TWE=");
  EXPECT_EQ(rgbd::base64Encode({'M'}), "TQ==");
  EXPECT_EQ(rgbd::htmlEscape("<a href='x'>&\"</a>"), "&lt;a href=&#39;x&#39;&gt;&amp;&quot;&lt;/a&gt;");
}

TEST(Report, BarChartHasABarPerRowAndGroup) {
  for (size_t rows : {1u, 4u, 9u, 13u}) {
    const rgbd::Table1 t = table(rows);
    const std::string svg = rgbd::table1BarChartSvg(t);
    // One bar per row for each sequence and for the mean, plus the mean's background.
    EXPECT_EQ(count(svg, "<rect"), rows * (t.sequences.size() + 1) + 1) << rows;
    EXPECT_EQ(count(svg, "<svg"), 1u);
    EXPECT_NE(svg.find("seq&lt;1&gt;"), std::string::npos);
    EXPECT_NE(svg.find("empty (no labels)"), std::string::npos);
  }
}

TEST(Report, PrCurvesOnePolylinePerRowWithTrueHypotheses) {
  const rgbd::Table1 t = table(6);
  const std::string svg = rgbd::prCurvesSvg(t);
  EXPECT_EQ(count(svg, "<polyline"), 6u);
  EXPECT_EQ(count(svg, "stroke-dasharray='6,3'"), 3u);  // the paper rows
  EXPECT_NE(svg.find("method-0  AP 0.500"), std::string::npos) << svg;  // 1 at 0.25, 1 at 0.5
  rgbd::Table1 none = table(1);
  none.voc_pr["method-0"] = rgbd::precisionRecall({{0.9f, false}}, 4);
  EXPECT_EQ(count(rgbd::prCurvesSvg(none), "<polyline"), 0u);
  EXPECT_NE(rgbd::prCurvesSvg(none).find("no true hypothesis"), std::string::npos);
}

TEST(Report, PageIsSelfContained) {
  rgbd::ExampleFrame e;
  e.sequence = "seq<1>";
  e.frame = "0.000000";
  e.caption = "multi-scale correct";
  e.image = {1, 2, 3};
  e.link = "seq/0.000000.png";
  const std::string html = rgbd::htmlReport(table(4), {e}, "Title & more", "<p>notes</p>");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<title>Title &amp; more</title>"), std::string::npos);
  EXPECT_EQ(count(html, "<svg"), 2u);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(count(html, "http://"), count(html, "http://www.w3.org/2000/svg"));  // only the SVG namespace
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_NE(html.find("src='data:image/jpeg;base64,AQID'"), std::string::npos);
  EXPECT_NE(html.find("<a href='seq/0.000000.png'>"), std::string::npos);
  EXPECT_EQ(count(html, "<table>"), 5u);  // Table 1, false positives, outcomes, VOC AP, centre AP
  EXPECT_NE(html.find("<td class='na' title='no labelled frame'>-</td>"), std::string::npos);
}

TEST(Report, FalsePositivesPerNegativeFrame) {
  rgbd::Table1 t = table(2);
  rgbd::OutcomeCounts c;  // "empty": 3 frames without a label, 1 false positive
  c.add(rgbd::FrameOutcome::kFalsePositive, false);
  c.add(rgbd::FrameOutcome::kCorrectRejection, false);
  c.add(rgbd::FrameOutcome::kCorrectRejection, false);
  t.outcomes["method-0"]["empty"] = c;
  const std::string html = rgbd::htmlReport(t, {}, "t", "");
  const size_t section = html.find("<h2>False positives per frame without a label</h2>");
  ASSERT_NE(section, std::string::npos);
  const std::string fp = html.substr(section, html.find("<h2>", section + 1) - section);
  // method-0: "seq<1>" has no negative frame, "empty" 1/3 (red-tinted), and 1/3 over all.
  EXPECT_NE(fp.find("<th class='row'>method-0</th><td class='na' title='no frame without a label'>-</td>"
                    "<td style='background:#ffcdcd'>0.33</td><td class='mean' style='background:#ffcdcd'>0.33</td>"),
            std::string::npos)
      << fp;
  // method-1 (paper) has no outcome at all: every cell "-".
  EXPECT_EQ(count(fp, "title='no frame without a label'>-</td>"), 4u) << fp;
  EXPECT_NE(fp.find("<th class='row'>method-0</th><td>0</td><td>1</td><td>0</td><td>2</td><td>3</td><td>1</td>"), std::string::npos) << fp;
}

}  // namespace
