// whitened-hog's network terms: the model file keeps them; a segment the network looked at is
// scored with them and one it did not by the combiner without them; evidence made another way
// than the model's is not scored.
#include <gtest/gtest.h>

#include <cmath>

#include "rgbd/hog_detector/detector.hpp"
#include "rgbd/hog_detector/whitened.hpp"
#include "test_images.hpp"
#include "test_models.hpp"
#include "test_support.hpp"

namespace {

namespace w = rgbd::whitened;
using rgbd::whitened_test::networkModel;

rgbd::Segment segmentAt(int id, cv::Rect box) {
  rgbd::Segment s;
  s.id = id;
  s.bbox = box;
  s.num_points = box.area();
  s.centroid = Eigen::Vector3f(0.1f * id, 0, 1.5f);
  s.extent = Eigen::Vector3f(0.3f, 0.2f, 0.1f);
  return s;
}

rgbd::SegmentEvidence evidenceFor(int id, float backpack, float e0) {
  rgbd::SegmentEvidence e;
  e.segment_id = id;
  e.crop = {0, 0, 64, 64};
  e.backpack = backpack;
  e.embedding = {e0, 0.0f};
  return e;
}

TEST(NetworkTerm, FeaturesAreTheEmbeddingsLogitAndTheScoresLogOdds) {
  const w::Model m = networkModel();
  const w::NetworkFeatures f = m.network.featuresOf(evidenceFor(1, 0.5f, 5.0f));
  EXPECT_DOUBLE_EQ(f.embedding, -0.5 + (5.0 - 1.0) / 2.0);
  EXPECT_DOUBLE_EQ(f.backpack, 0.0);  // log(0.5 / 0.5)
  EXPECT_NEAR(f.handbag, std::log(1e-4 / (1 - 1e-4)), 1e-9);  // 0 is clamped to 1e-4
  EXPECT_DOUBLE_EQ(m.network.embeddingLogit({1.0f}), 0.0);     // another length: no term
  const w::Combiner& c = m.combiner(w::kEveryTerm);
  EXPECT_DOUBLE_EQ(c.logit(9, 0, 0, 0, f), -8.0 + 9.0 + 2 * 1.5 + 0.0);
  EXPECT_EQ(w::parseTerms("hog,shape,colour,net-scores,net-embedding"), w::kEveryTerm);
  EXPECT_EQ(w::parseTerms("network"), w::kNetworkTerms);
  EXPECT_EQ(w::termsName(w::kEveryTerm), "hog,shape,colour,net-scores,net-embedding");
  EXPECT_THROW(w::parseTerms("hog,nets"), std::invalid_argument);
}

TEST(NetworkTerm, ModelFileKeepsTheNetworkAndTheDefaultTerms) {
  const w::Model m = networkModel();
  rgbd::test::TempDir dir;
  const std::string path = dir.str() + "/m.json";
  m.save(path);
  const w::Model back = w::Model::load(path);
  EXPECT_EQ(back.network.features, "test-crops");
  EXPECT_EQ(back.network.weights, m.network.weights);
  EXPECT_EQ(back.network.scale, m.network.scale);
  EXPECT_EQ(back.default_terms, w::kEveryTerm);
  EXPECT_EQ(back.combiner(w::kEveryTerm).network_weights, m.combiner(w::kEveryTerm).network_weights);
  // A model without the network writes neither key: older models' bytes do not change.
  w::Model plain = rgbd::whitened_test::tinyModel(rgbd::detector_test::texturedImage({96, 128}, 11));
  const nlohmann::json j = plain.toJson();
  EXPECT_FALSE(j.contains("network"));
  EXPECT_FALSE(j.contains("default_terms"));
  EXPECT_FALSE(j["combiners"][0].contains("network_weights"));
  // A network combiner without a network is refused, naming the file.
  nlohmann::json broken = m.toJson();
  broken.erase("network");
  try {
    w::Model::fromJson(broken, "x.json");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("model 'x.json': combiner 'hog,shape,colour,net-scores,net-embedding' has "
                                         "network terms but the model has no network"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(w::Scorer(plain, w::kEveryTerm), std::invalid_argument);
}

TEST(NetworkTerm, WithEvidenceTheSegmentsTheNetworkSawAreScoredWithoutItTheCombinerWithout) {
  const cv::Mat proto = rgbd::detector_test::texturedImage({96, 128}, 11);
  const w::Scorer scorer(networkModel(), w::kEveryTerm);
  cv::Mat scene = rgbd::detector_test::smoothBackground({640, 480});
  const cv::Rect bag(300, 200, 96, 128), other(40, 40, 96, 128);
  proto.copyTo(scene(bag));
  rgbd::Segmentation seg;
  seg.frame_width = 640;
  seg.frame_height = 480;
  seg.segments = {segmentAt(1, other), segmentAt(2, bag)};
  const auto plain = scorer.score(scene, seg);  // no evidence: the fallback for both
  ASSERT_EQ(plain.size(), 2u);
  EXPECT_FALSE(plain[1].network);
  EXPECT_DOUBLE_EQ(plain[1].logit, -8.0 + plain[1].hog);
  rgbd::NetworkEvidence ev;
  ev.features = "test-crops";
  ev.num_segments = 2;
  ev.segments = {evidenceFor(2, 0.5f, 5.0f)};  // segment 1 was not looked at
  const auto both = scorer.score(scene, seg, &ev);
  EXPECT_FALSE(both[0].network);
  EXPECT_LT(both[0].logit, -1e299);  // not among the segments the network looked at: no candidate
  EXPECT_TRUE(both[1].network);
  EXPECT_NEAR(both[1].logit, -8.0 + both[1].hog + 2 * 1.5, 1e-6);
  EXPECT_DOUBLE_EQ(both[1].threshold_logit, 0.0);  // logit(0.5)
  // Evidence made another way (other crops, another network) is not scored.
  ev.features = "other-crops";
  EXPECT_FALSE(scorer.scores(ev));
  const auto other_way = scorer.score(scene, seg, &ev);
  EXPECT_FALSE(other_way[1].network);
  EXPECT_DOUBLE_EQ(other_way[1].logit, plain[1].logit);
}

TEST(NetworkTerm, TheDetectorDecidesWithTheModelsDefaultTerms) {
  rgbd::DetectorParams p;
  p.methods = {rgbd::DetectionMethod::kMultiScale};  // no file loaded; the model is set here
  rgbd::HogDetector det(p);
  det.setModel(networkModel());
  EXPECT_EQ(det.scorer()->terms(), w::kEveryTerm);  // kAutoTerms: the model's default_terms
  p.whitened_terms = w::kAllTerms;
  rgbd::HogDetector hog_only(p);
  hog_only.setModel(networkModel());
  EXPECT_EQ(hog_only.scorer()->terms(), w::kAllTerms);
}

}  // namespace
