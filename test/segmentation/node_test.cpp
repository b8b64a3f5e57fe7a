// The two nodes over real udpm multicast inside a private network namespace:
// frames played from a log -> cloud-filter -> segmenter -> segment lists that
// carry the frames' seq and utime and find the two boxes.
#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>
#include <set>

#include "rgbd/frame_t.hpp"
#include "rgbd/message_validation.hpp"
#include "rgbd/segment_list_t.hpp"
#include "rgbd/segmentation.hpp"
#include "synthetic_scene.hpp"
#include "test_log.hpp"
#include "test_support.hpp"

TEST(Nodes, CloudFilterAndSegmenterOverUdpm) {
  RGBD_REQUIRE_NETNS();
  rgbd::test::TempDir dir;
  const auto scene = rgbd::synthetic::makeTwoBoxScene();
  const std::string frames = dir.str() + "/frames.lcmlog", out = dir.str() + "/segments.lcmlog";
  {
    lcm::LogFile log(frames, "w");
    ASSERT_TRUE(log.good());
    for (int i = 0; i < 4; ++i) {
      rgbd::RgbdFrame f = scene.frame;
      f.seq = 10 + i;
      f.utime = 1700000000000000 + i * 300000;  // 0.3 s apart: both nodes keep up
      ASSERT_TRUE(rgbd::test::appendToLog(log, "RGBD_FRAME", rgbd::encodeFrame(f, rgbd::FrameEncoding{}), f.utime, i));
    }
  }
  const std::string bin = rgbd::test::binDir();
  const std::string script =
      "URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'\n"
      "lcm-logger --lcm-url=\"$URL\" -c RGBD_SEGMENTS " + out + " >/dev/null 2>&1 & L=$!\n" +
      bin + "/segmenter --lcm-url \"$URL\" >" + dir.str() + "/s.log 2>&1 & S=$!\n" +
      bin + "/cloud-filter --lcm-url \"$URL\" >" + dir.str() + "/f.log 2>&1 & F=$!\n"
      // Play only once both nodes have subscribed (they log their URL right before):
      // on a loaded machine their start-up can take longer than any fixed sleep.
      "for i in $(seq 300); do grep -q 'LCM udpm' " + dir.str() + "/s.log && grep -q 'LCM udpm' " + dir.str() +
      "/f.log && break; sleep 0.1; done\n"
      "sleep 0.5\n"
      "lcm-logplayer --lcm-url=\"$URL\" " + frames + "\n"
      "sleep 2\n"
      "kill -INT $F $S; wait $F; RF=$?; wait $S; RS=$?\n"
      "kill -INT $L; wait $L\n"
      "cat " + dir.str() + "/f.log " + dir.str() + "/s.log\n"
      "echo \"filter=$RF segmenter=$RS\"\n";
  const rgbd::test::CommandResult r = rgbd::test::runInPrivateNetwork(script);
  EXPECT_NE(r.output.find("filter=0 segmenter=0"), std::string::npos) << r.output;  // clean exit on SIGINT

  lcm::LogFile log(out, "r");
  ASSERT_TRUE(log.good()) << r.output;
  std::set<int64_t> seqs;
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    rgbd::segment_list_t msg;
    ASSERT_EQ(rgbd::decodeAndValidate(ev->data, ev->datalen, msg), "");
    EXPECT_EQ(msg.utime, 1700000000000000 + (msg.seq - 10) * 300000);
    const rgbd::Segmentation s = rgbd::fromMessage(msg);
    EXPECT_EQ(s.segments.size(), 2u);
    EXPECT_EQ(s.label_step, 2);
    seqs.insert(msg.seq);
  }
  // udpm may lose a frame; most must arrive.
  EXPECT_GE(seqs.size(), 3u) << r.output;
}
