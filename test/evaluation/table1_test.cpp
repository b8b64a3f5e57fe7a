// The report's measure and Table 1 bookkeeping, on hand-made detections.
#include <gtest/gtest.h>

#include "rgbd/hog_detector/detector.hpp"
#include "rgbd/evaluation/table1.hpp"

#include <optional>
#include <tuple>

namespace {

using rgbd::DetectionMethod;

rgbd::Detection det(DetectionMethod m, float score, cv::Rect box) {
  rgbd::Detection d;
  d.method = m;
  d.score = score;
  d.box = box;
  return d;
}

TEST(Evaluation, CentreInsideLabelledBox) {
  const std::vector<cv::Rect> labels{{100, 100, 50, 50}};
  EXPECT_TRUE(rgbd::centreInside({90, 90, 40, 40}, labels));    // centre (110, 110)
  EXPECT_FALSE(rgbd::centreInside({0, 0, 40, 40}, labels));
  EXPECT_FALSE(rgbd::centreInside({130, 130, 40, 40}, labels));  // centre (150, 150): just outside
  EXPECT_FALSE(rgbd::centreInside({100, 100, 10, 10}, {}));
}

TEST(Evaluation, AveragePrecision) {
  EXPECT_DOUBLE_EQ(rgbd::averagePrecision({{0.9f, true}, {0.8f, true}}, 2), 1.0);
  EXPECT_DOUBLE_EQ(rgbd::averagePrecision({{0.9f, false}, {0.8f, true}}, 1), 0.5);
  // Recall 0.5 at precision 1, then recall 1 at precision 2/3.
  EXPECT_NEAR(rgbd::averagePrecision({{0.9f, true}, {0.5f, false}, {0.4f, true}}, 2), 0.5 + 0.5 * 2.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(rgbd::averagePrecision({{0.9f, true}}, 2), 0.5);  // half the boxes never found
  EXPECT_DOUBLE_EQ(rgbd::averagePrecision({}, 0), 0.0);
}

TEST(Evaluation, Table1FractionsPerMethodAndSequence) {
  rgbd::Table1Builder b(rgbd::allMethods());
  const std::vector<cv::Rect> bag{{100, 100, 100, 100}};
  b.beginSequence("seq-a");
  for (int f = 0; f < 4; ++f) {
    rgbd::DetectionList l;
    // multi-scale right on 3 of 4 frames, image-only on 1, single-scale never, target scaling absent.
    l.detections.push_back(det(DetectionMethod::kMultiScale, 0.9f, f < 3 ? cv::Rect(120, 120, 40, 40) : cv::Rect(0, 0, 9, 9)));
    l.detections.push_back(det(DetectionMethod::kMultiScale, 0.5f, {300, 300, 40, 40}));
    l.detections.push_back(det(DetectionMethod::kImageOnly, 0.7f, f == 0 ? cv::Rect(130, 130, 20, 20) : cv::Rect(400, 0, 9, 9)));
    l.detections.push_back(det(DetectionMethod::kSingleScale, 0.6f, {0, 300, 20, 20}));
    b.addFrame(l, bag);
  }
  b.addFrame(rgbd::DetectionList{}, {});  // an unlabelled frame: counted, not scored
  b.beginSequence("seq-b");
  rgbd::DetectionList l;
  l.detections.push_back(det(DetectionMethod::kTargetScaling, 0.3f, {120, 120, 40, 40}));
  b.addFrame(l, bag);
  const rgbd::Table1 t = b.table();
  EXPECT_EQ(t.sequences, (std::vector<std::string>{"seq-a", "seq-b"}));
  EXPECT_DOUBLE_EQ(t.fraction.at("multi-scale").at("seq-a"), 0.75);
  EXPECT_DOUBLE_EQ(t.fraction.at("image-only").at("seq-a"), 0.25);
  EXPECT_DOUBLE_EQ(t.fraction.at("single-scale").at("seq-a"), 0.0);
  EXPECT_DOUBLE_EQ(t.fraction.at("target-scaling").at("seq-a"), 0.0);
  EXPECT_DOUBLE_EQ(t.fraction.at("target-scaling").at("seq-b"), 1.0);
  EXPECT_EQ(t.frames.at("seq-a"), 5);
  EXPECT_EQ(t.labelled_frames.at("seq-a"), 4);
  // multi-scale: true at 0.9 on frames 1-3 (precision 1, recall 0.75), the rest false.
  EXPECT_NEAR(t.ap.at("multi-scale").at("seq-a"), 0.75, 1e-9);

  const nlohmann::json j = t.toJson();
  EXPECT_EQ(j["sequences"][1], "seq-b");
  EXPECT_DOUBLE_EQ(j["methods"]["multi-scale"]["seq-a"].get<double>(), 0.75);
  EXPECT_TRUE(j["ap"].is_object());
  const std::string md = t.toMarkdown();
  EXPECT_NE(md.find("| multi-scale | 0.75 | 0.00 |"), std::string::npos) << md;

  // A sequence without labels has no fraction: "-" in Markdown, left out of the mean.
  b.beginSequence("seq-empty");
  b.addFrame(l, {});
  const rgbd::Table1 te = b.table();
  EXPECT_EQ(te.labelled_frames.at("seq-empty"), 0);
  EXPECT_DOUBLE_EQ(te.meanFraction("multi-scale"), 0.75 / 2);
  EXPECT_NE(te.toMarkdown().find("| multi-scale | 0.75 | 0.00 | - | 0.38 |"), std::string::npos) << te.toMarkdown();
}

}  // namespace

namespace {

TEST(Evaluation, VocMatchingNeedsIouAndClaimsEachBoxOnce) {
  const std::vector<cv::Rect> labels{{100, 100, 100, 100}, {400, 100, 50, 50}};
  std::vector<rgbd::Detection> hyp{det(DetectionMethod::kMultiScale, 0.5f, {110, 110, 100, 100}),   // IoU 0.68: true
                                   det(DetectionMethod::kMultiScale, 0.9f, {100, 100, 100, 100}),   // exact: true, first
                                   det(DetectionMethod::kMultiScale, 0.7f, {400, 100, 50, 100}),    // IoU 0.5: true
                                   det(DetectionMethod::kMultiScale, 0.8f, {140, 140, 20, 20})};    // centre in, IoU 0.04
  const auto m = rgbd::matchVoc(hyp, labels, 0.5);
  ASSERT_EQ(m.size(), 4u);
  // Best first: 0.9 claims box 0; 0.8 is too small; 0.7 claims box 1 at IoU exactly 0.5; 0.5 finds box 0 taken.
  EXPECT_EQ(m[0], std::make_pair(0.9f, true));
  EXPECT_EQ(m[1], std::make_pair(0.8f, false));
  EXPECT_EQ(m[2], std::make_pair(0.7f, true));
  EXPECT_EQ(m[3], std::make_pair(0.5f, false));
  EXPECT_TRUE(rgbd::matchVoc(hyp, {}, 0.5)[0].second == false);
}

TEST(Evaluation, PrecisionRecallCurve) {
  const rgbd::PrCurve c = rgbd::precisionRecall({{0.2f, true}, {0.9f, true}, {0.5f, false}}, 4);
  EXPECT_EQ(c.score, (std::vector<float>{0.9f, 0.5f, 0.2f}));
  EXPECT_EQ(c.recall, (std::vector<double>{0.25, 0.25, 0.5}));
  EXPECT_EQ(c.precision, (std::vector<double>{1.0, 0.5, 2.0 / 3.0}));
  EXPECT_NEAR(rgbd::averagePrecision(c), 0.25 + 0.25 * 2.0 / 3.0, 1e-12);
}

TEST(Evaluation, VocApPooledAndNegativeFramesCountAsFalse) {
  rgbd::Table1Builder b({DetectionMethod::kMultiScale, DetectionMethod::kImageOnly});
  const std::vector<cv::Rect> bag{{100, 100, 100, 100}};
  b.beginSequence("a", /*negatives_known=*/true);
  rgbd::DetectionList hit;
  hit.detections.push_back(det(DetectionMethod::kMultiScale, 0.6f, {105, 100, 100, 100}));
  b.addFrame(hit, bag);
  rgbd::DetectionList fp;  // a frame without a bag: its hypothesis is false, better scored than the hit
  fp.detections.push_back(det(DetectionMethod::kMultiScale, 0.9f, {300, 300, 50, 50}));
  b.addFrame(fp, {});
  b.beginSequence("b");  // no labels.csv: the frame without boxes is not scored
  b.addFrame(fp, {});
  b.addFrame(hit, bag);
  const rgbd::Table1 t = b.table();
  EXPECT_EQ(t.voc_positives, 2);
  EXPECT_DOUBLE_EQ(t.voc_ap.at("multi-scale").at("a"), 0.5);  // precision 1/2 at recall 1
  EXPECT_DOUBLE_EQ(t.voc_ap.at("multi-scale").at("b"), 1.0);
  // Pooled: 0.9 F, 0.6 T, 0.6 T -> recall 1 at precision 2/3.
  EXPECT_NEAR(t.voc_ap_all.at("multi-scale"), 2.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(t.voc_ap_all.at("image-only"), 0.0);
  EXPECT_EQ(t.labelled_frames.at("a"), 1);  // the fractions still count labelled frames only
  EXPECT_DOUBLE_EQ(t.fraction.at("multi-scale").at("a"), 1.0);
  EXPECT_DOUBLE_EQ(t.meanFraction("multi-scale"), 1.0);
  const nlohmann::json j = t.toJson();
  EXPECT_DOUBLE_EQ(j["voc"]["iou"].get<double>(), 0.5);
  EXPECT_NEAR(j["voc"]["ap_all"]["multi-scale"].get<double>(), 2.0 / 3.0, 1e-12);
  // The curve keeps the points where recall grows: (0.5, 0.5), (1, 2/3).
  EXPECT_EQ(j["voc"]["pr"]["multi-scale"]["recall"], nlohmann::json::array({0.5, 1.0}));
  EXPECT_EQ(j["voc"]["pr"]["multi-scale"]["hypotheses"].get<int>(), 3);
}

TEST(Evaluation, RowsOfAnotherModeAndCsv) {
  rgbd::Table1Builder fast({DetectionMethod::kMultiScale}), paper({DetectionMethod::kMultiScale});
  const std::vector<cv::Rect> bag{{100, 100, 100, 100}};
  rgbd::DetectionList hit;
  hit.detections.push_back(det(DetectionMethod::kMultiScale, 0.6f, {100, 100, 100, 100}));
  fast.beginSequence("s");
  fast.addFrame(hit, bag);
  paper.beginSequence("s");
  paper.addFrame(rgbd::DetectionList{}, bag);
  rgbd::Table1 t = fast.table();
  t.mode["multi-scale"] = "fast";
  rgbd::Table1 p = paper.table();
  p.mode["multi-scale"] = "paper";
  t.addRows(p, " (paper)");
  EXPECT_EQ(t.methods, (std::vector<std::string>{"multi-scale", "multi-scale (paper)"}));
  EXPECT_DOUBLE_EQ(t.fraction.at("multi-scale (paper)").at("s"), 0.0);
  EXPECT_EQ(t.toJson()["modes"]["multi-scale (paper)"], "paper");
  EXPECT_THROW(t.addRows(p, " (paper)"), std::invalid_argument);
  const std::string csv = t.toCsv();
  EXPECT_NE(csv.find("method,mode,sequence,labelled_frames,frames,fraction,ap_centre,ap_voc\n"), std::string::npos);
  EXPECT_NE(csv.find("multi-scale,fast,s,1,1,1,1,1\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("multi-scale (paper),paper,s,1,1,0,0,0\n"), std::string::npos) << csv;
}

}  // namespace

namespace {

// Each frame's outcome per method is known by construction: multi-scale always reports,
// image-only reports only on frames 0 and 2 (a threshold that found nothing elsewhere).
TEST(Evaluation, FrameOutcomesRecordsAndFalsePositivesPerNegativeFrame) {
  rgbd::Table1Builder b({DetectionMethod::kMultiScale, DetectionMethod::kImageOnly});
  const std::vector<cv::Rect> bag{{100, 100, 100, 100}};
  const cv::Rect on_bag(120, 120, 40, 40), elsewhere(400, 300, 40, 40);
  b.beginSequence("a", /*negatives_known=*/true);
  auto frame = [&](std::optional<cv::Rect> multi, std::optional<cv::Rect> image, const std::vector<cv::Rect>& labels,
                   double t) {
    rgbd::DetectionList l;
    if (multi) l.detections.push_back(det(DetectionMethod::kMultiScale, 0.25f, *multi));
    if (multi) l.detections.push_back(det(DetectionMethod::kMultiScale, 0.125f, on_bag));  // not the best
    if (image) l.detections.push_back(det(DetectionMethod::kImageOnly, 0.5f, *image));
    b.addFrame(l, labels, t);
  };
  frame(on_bag, on_bag, bag, 10.5);              // multi found, image found
  frame(elsewhere, std::nullopt, bag, 11.0);     // multi false positive (wrong place), image missed
  frame(elsewhere, elsewhere, {}, 11.5);         // both false positives on a negative frame
  frame(elsewhere, std::nullopt, {}, 12.0);      // multi false positive, image correct rejection
  b.beginSequence("b");                          // no labels.csv: not scored, no records
  frame(on_bag, on_bag, {}, 1.0);
  b.beginSequence("c", true);                    // labelled frames only: no negative frame
  frame(on_bag, on_bag, bag, 2.0);
  const rgbd::Table1 t = b.table();

  const rgbd::OutcomeCounts m = t.outcomesOf("multi-scale", "a"), i = t.outcomesOf("image-only", "a");
  EXPECT_EQ(std::make_tuple(m.found, m.false_positive, m.missed, m.correct_rejection), std::make_tuple(1, 3, 0, 0));
  EXPECT_EQ(std::make_tuple(i.found, i.false_positive, i.missed, i.correct_rejection), std::make_tuple(1, 1, 1, 1));
  EXPECT_EQ(m.negative_frames, 2);
  EXPECT_EQ(m.negative_false_positives, 2);
  EXPECT_EQ(i.negative_false_positives, 1);
  EXPECT_DOUBLE_EQ(m.falsePositivesPerNegativeFrame().value(), 1.0);
  EXPECT_DOUBLE_EQ(i.falsePositivesPerNegativeFrame().value(), 0.5);
  EXPECT_FALSE(t.outcomesOf("image-only", "c").falsePositivesPerNegativeFrame());
  EXPECT_EQ(t.outcomesOf("image-only", "b").negative_frames, 0);
  EXPECT_EQ(t.outcomesAll("image-only").found, 2);  // a and c
  EXPECT_DOUBLE_EQ(t.fraction.at("image-only").at("a"), 0.5);  // Table 1 as before

  const nlohmann::json j = t.toJson();
  const nlohmann::json& ji = j["outcomes"]["image-only"];
  EXPECT_DOUBLE_EQ(ji["false_positives_per_negative_frame"].get<double>(), 0.5);
  EXPECT_EQ(ji["negative_frames"].get<int>(), 2);
  EXPECT_EQ(ji["negative_false_positives"].get<int>(), 1);
  EXPECT_EQ(ji["missed"].get<int>(), 1);
  EXPECT_EQ(ji["correct_rejection"].get<int>(), 1);
  EXPECT_TRUE(ji["sequences"]["c"]["false_positives_per_negative_frame"].is_null());
  EXPECT_DOUBLE_EQ(j["outcomes"]["multi-scale"]["sequences"]["a"]["false_positives_per_negative_frame"].get<double>(), 1.0);
  EXPECT_EQ(j["methods"]["image-only"].size(), 3u);  // the old keys keep their shape

  const std::string csv = t.framesCsv();
  EXPECT_EQ(csv,
            "sequence,timestamp,method,x,y,w,h,score,outcome\n"
            "a,10.500000,multi-scale,120,120,40,40,0.25,found\n"
            "a,10.500000,image-only,120,120,40,40,0.5,found\n"
            "a,11.000000,multi-scale,400,300,40,40,0.25,false_positive\n"
            "a,11.000000,image-only,,,,,,missed\n"
            "a,11.500000,multi-scale,400,300,40,40,0.25,false_positive\n"
            "a,11.500000,image-only,400,300,40,40,0.5,false_positive\n"
            "a,12.000000,multi-scale,400,300,40,40,0.25,false_positive\n"
            "a,12.000000,image-only,,,,,,correct_rejection\n"
            "c,2.000000,multi-scale,120,120,40,40,0.25,found\n"
            "c,2.000000,image-only,120,120,40,40,0.5,found\n");

  const std::string md = t.toMarkdown();
  EXPECT_NE(md.find("| multi-scale | 1.00 | - | - | 1.00 |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| image-only | 0.50 | - | - | 0.50 |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| image-only | 2 | 1 | 1 | 1 | 2 | 1 | 0.50 |\n"), std::string::npos) << md;
}

TEST(Evaluation, FrameRecordsOfAnotherModeInterleave) {
  rgbd::Table1Builder fast({DetectionMethod::kMultiScale}), paper({DetectionMethod::kMultiScale});
  const std::vector<cv::Rect> bag{{100, 100, 100, 100}};
  rgbd::DetectionList hit;
  hit.detections.push_back(det(DetectionMethod::kMultiScale, 0.5f, {120, 120, 40, 40}));
  for (rgbd::Table1Builder* b : {&fast, &paper}) {
    b->beginSequence("s", true);
    b->addFrame(b == &fast ? hit : rgbd::DetectionList{}, bag, 1.0);
    b->addFrame(hit, {}, 2.0);
  }
  rgbd::Table1 t = fast.table();
  t.addRows(paper.table(), " (paper)");
  EXPECT_EQ(t.framesCsv(),
            "sequence,timestamp,method,x,y,w,h,score,outcome\n"
            "s,1.000000,multi-scale,120,120,40,40,0.5,found\n"
            "s,1.000000,multi-scale (paper),,,,,,missed\n"
            "s,2.000000,multi-scale,120,120,40,40,0.5,false_positive\n"
            "s,2.000000,multi-scale (paper),120,120,40,40,0.5,false_positive\n");
  EXPECT_EQ(t.outcomesAll("multi-scale (paper)").missed, 1);
  EXPECT_DOUBLE_EQ(t.toJson()["outcomes"]["multi-scale (paper)"]["false_positives_per_negative_frame"].get<double>(), 1.0);
}

}  // namespace
