// The node skeleton over LCM's in-process memq:// provider: good messages reach
// the handler, malformed ones are counted as rejected, gaps as dropped.
#include <gtest/gtest.h>

#include "rgbd/lcm_node.hpp"
#include "test_messages.hpp"
#include "test_log.hpp"
#include "test_support.hpp"

using namespace rgbd;

TEST(LcmNode, DeliversGoodRejectsBadCountsGaps) {
  NodeOptions opts;
  opts.module = "test-node";
  opts.lcm_url = "memq://";
  LcmNode node(opts);
  std::vector<int64_t> seen;
  node.subscribe<frame_t>("RGBD_FRAME", [&](const frame_t& f) { seen.push_back(f.seq); }, 10);
  int statuses = 0;
  node.subscribe<status_t>("RGBD_STATUS", [&](const status_t&) { ++statuses; }, 10);

  for (int64_t seq : {1, 2, 5}) {
    const frame_t f = test::makeFrame(32, 24, true, seq);
    node.lcm().publish("RGBD_FRAME", &f);
  }
  frame_t bad = test::makeFrame(32, 24, false, 6);
  bad.color_encoding = 9;
  node.lcm().publish("RGBD_FRAME", &bad);
  const uint8_t junk[] = {1, 2, 3};
  node.lcm().publish("RGBD_FRAME", junk, sizeof(junk));
  for (int i = 0; i < 10; ++i) node.spinOnce(0);

  EXPECT_EQ(seen, (std::vector<int64_t>{1, 2, 5}));
  EXPECT_EQ(node.counters().received, 5);
  EXPECT_EQ(node.counters().rejected, 2);
  EXPECT_EQ(node.counters().rejected_by_channel.at("RGBD_FRAME"), 2);
  EXPECT_EQ(node.counters().dropped, 2);  // 3 and 4 never came
  EXPECT_NE(node.counters().last_error.find("RGBD_FRAME"), std::string::npos);

  node.publishStatus();
  for (int i = 0; i < 3; ++i) node.spinOnce(0);
  EXPECT_EQ(statuses, 1);
}

TEST(LcmNode, UrlResolution) {
  unsetenv("LCM_DEFAULT_URL");
  EXPECT_EQ(resolveLcmUrl(""), kDefaultLcmUrl);
  EXPECT_NE(std::string(kDefaultLcmUrl).find("recv_buf_size"), std::string::npos);
  setenv("LCM_DEFAULT_URL", "memq://", 1);
  EXPECT_EQ(resolveLcmUrl(""), "memq://");
  EXPECT_EQ(resolveLcmUrl("udpm://239.255.76.67:7667?ttl=0"), "udpm://239.255.76.67:7667?ttl=0");
  unsetenv("LCM_DEFAULT_URL");
}

TEST(LcmNode, BadUrlIsAnError) {
  NodeOptions opts;
  opts.module = "test-node";
  opts.lcm_url = "nosuchprovider://x";
  EXPECT_THROW(LcmNode node(opts), std::runtime_error);
}

// An offline run over the file:// provider ends at the end of the log instead of spinning.
TEST(LcmNode, FileProviderRunEndsAtTheEndOfTheLog) {
  test::TempDir dir;
  const std::string log = dir.str() + "/frames.lcmlog";
  {
    lcm::LogFile out(log, "w");
    for (int64_t seq = 0; seq < 3; ++seq)
      ASSERT_TRUE(test::appendToLog(out, "RGBD_FRAME", test::makeFrame(32, 24, true, seq), 1700000000000000 + seq));
  }
  NodeOptions opts;
  opts.module = "test-node";
  opts.lcm_url = "file://" + log + "?speed=0";
  LcmNode node(opts);
  int seen = 0;
  node.subscribe<frame_t>("RGBD_FRAME", [&](const frame_t&) { ++seen; }, 10);
  for (int i = 0; i < 1000 && node.ok(); ++i) node.spinOnce(10);
  EXPECT_FALSE(node.ok());
  EXPECT_EQ(seen, 3);
}
