// The stages run inside one process on generated frames (rgbd-bench's in-process column).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rgbd/config.hpp"
#include "rgbd/pipeline_bench/in_process.hpp"

TEST(InProcess, EveryStageCostsSomethingAndItsMessagesAddToIt) {
  const auto cost = rgbd::bench::inProcessCosts("synthetic:seg09-floor?frames=6", false, 6, rgbd::configDir());
  // dnn-detector is there when its network file is (../shared/models).
  const bool network = cost.count("dnn-detector") > 0;
  ASSERT_EQ(cost.size(), network ? 5u : 4u);
  std::vector<const char*> stages{"cloud-filter", "segmenter", "hog-detector"};
  if (network) stages.push_back("dnn-detector");
  for (const char* stage : stages) {
    SCOPED_TRACE(stage);
    ASSERT_TRUE(cost.count(stage));
    const rgbd::bench::StageCost& c = cost.at(stage);
    EXPECT_EQ(c.frames, 5);  // 6 frames, the first one a warm-up
    EXPECT_GT(c.algorithm_ms, 0.0);
    EXPECT_GE(c.with_messages_ms, c.algorithm_ms);
  }
  const rgbd::bench::StageCost& capture = cost.at("kinect-capture");
  EXPECT_TRUE(std::isnan(capture.algorithm_ms));  // its algorithm is the source
  EXPECT_GT(capture.with_messages_ms, 0.0);       // encoding the frame
}

TEST(InProcess, AMissingSourceIsAOneLineError) {
  EXPECT_THROW(rgbd::bench::inProcessCosts("tum:/nonexistent/sequence", false, 3, rgbd::configDir()), std::exception);
}
