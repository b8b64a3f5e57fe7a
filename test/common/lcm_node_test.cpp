// The node skeleton over LCM's in-process memq:// provider: good messages reach
// the handler, malformed ones are counted as rejected, gaps as dropped.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <thread>
#include <vector>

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

// A node's frames allocate and free megabytes; with glibc's defaults each frame's
// buffers came back as fresh pages (page faults: 6-7 ms for a JPEG decode on a VM).
// In a worker thread, as the nodes' LatestWorker does, after the first frame the same
// pattern must be served from memory the process kept.
TEST(LcmNode, KeepsFreedMemoryForTheNextFrame) {
  NodeOptions opts;
  opts.module = "test-node";
  opts.lcm_url = "memq://";
  LcmNode node(opts);
  long faults_after_first = -1;
  std::thread worker([&] {
    auto minorFaults = [] {
      rusage usage{};
      getrusage(RUSAGE_THREAD, &usage);
      return usage.ru_minflt;
    };
    long start = 0;
    for (int frame = 0; frame < 20; ++frame) {
      if (frame == 1) start = minorFaults();
      std::vector<std::vector<uint8_t>> buffers;
      for (int b = 0; b < 3; ++b) buffers.emplace_back(3 << 20, static_cast<uint8_t>(frame));  // touched
      volatile uint8_t sink = buffers[frame % 3][frame * 4096];
      (void)sink;
    }
    faults_after_first = minorFaults() - start;
  });
  worker.join();
  // 9 MiB a frame is 2304 pages; a handful of faults (stack, bookkeeping) is not a frame's worth.
  EXPECT_LT(faults_after_first, 200) << "frames 2-20 faulted fresh pages";
}
