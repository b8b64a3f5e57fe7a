// The foundation's promises, each shown with real processes over udpm inside
// a private network namespace (loopback only; nothing leaves the machine).
#include <gtest/gtest.h>

#include <filesystem>
#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>
#include <regex>

#include "rgbd/message_validation.hpp"
#include "test_support.hpp"

using namespace rgbd;
using nlohmann::json;

namespace {

const std::string kUrl = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";

std::string bin(const std::string& program) { return test::binDir() + "/" + program; }

json readJson(const std::string& path) {
  const std::string text = test::readFile(path);
  if (text.empty()) return json::object();
  return json::parse(text);
}

}  // namespace

// A 640x480 frame published 300 times at 30 Hz by one process is received by another,
// raw (1.5 MB a frame) and compressed (JPEG 90 + zlib 1).
TEST(LcmIntegration, FrameRoundTrip300At30Hz) {
  RGBD_REQUIRE_NETNS();
  test::TempDir dir;
  for (const std::string encoding : {"raw", "compressed"}) {
    const std::string summary = dir.str() + "/" + encoding + ".json";
    const std::string args = encoding == "raw" ? "--color raw --depth raw" : "--color jpeg --jpeg-quality 90 --depth zlib --zlib-level 1";
    const test::CommandResult r = test::runInPrivateNetwork(
        "export LCM_DEFAULT_URL='" + kUrl + "'\n" + bin("rgbd-monitor") + " --quiet --print-period 0 --channels RGBD_FRAME --summary " +
        summary + " &\nM=$!\nsleep 0.5\n" + bin("rgbd-test-publisher") + " --count 300 --rate 30 " + args +
        "\nsleep 0.5\nkill -INT $M\nwait $M\necho monitor-exit=$?\n");
    ASSERT_NE(r.output.find("monitor-exit=0"), std::string::npos) << r.output;
    const json s = readJson(summary);
    ASSERT_TRUE(s["channels"].contains("RGBD_FRAME")) << r.output;
    const json& c = s["channels"]["RGBD_FRAME"];
    std::cout << "[ round trip ] " << encoding << ": " << c["received"] << " of 300 frames, " << c["mean_bytes"]
              << " bytes each, " << c["rate_hz"] << " Hz, gaps " << c["seq_gaps"] << "\n";
    EXPECT_EQ(c["rejected"].get<int>(), 0);
    // UDP promises nothing, but with recv_buf_size on loopback FACTS.md measured 100%: allow one loss in 100.
    EXPECT_GE(c["received"].get<int>(), 297) << encoding;
    EXPECT_EQ(c["seq_first"].get<int>(), 0);
    EXPECT_EQ(c["seq_last"].get<int>(), 299);
  }
}

// A malformed message of each type (truncated, wrong sizes, unknown enum) is rejected with a
// counted reason, and the receiving process keeps running: the good messages sent after them arrive.
TEST(LcmIntegration, MalformedMessagesAreCountedAndTheReceiverKeepsRunning) {
  RGBD_REQUIRE_NETNS();
  test::TempDir dir;
  const std::string summary = dir.str() + "/summary.json";
  const test::CommandResult r = test::runInPrivateNetwork(
      "export LCM_DEFAULT_URL='" + kUrl + "'\n" + bin("rgbd-monitor") + " --quiet --print-period 0 --summary " + summary +
      " &\nM=$!\nsleep 0.5\n" + bin("rgbd-test-publisher") + " --mode malformed\nsleep 0.3\n" +
      bin("rgbd-test-publisher") + " --mode all-types\nsleep 0.5\nkill -0 $M && echo monitor-alive\nkill -INT $M\nwait $M\necho monitor-exit=$?\n");
  ASSERT_NE(r.output.find("monitor-alive"), std::string::npos) << r.output;
  ASSERT_NE(r.output.find("monitor-exit=0"), std::string::npos) << r.output;
  const json s = readJson(summary);
  for (const std::string channel : {"RGBD_FRAME", "RGBD_CLOUD", "RGBD_SEGMENTS", "RGBD_DETECTIONS"}) {
    ASSERT_TRUE(s["channels"].contains(channel)) << channel << "\n" << r.output;
    const json& c = s["channels"][channel];
    EXPECT_EQ(c["received"].get<int>(), 4) << channel;  // 3 malformed + 1 good
    EXPECT_EQ(c["rejected"].get<int>(), 3) << channel;
    int counted = 0;
    for (const auto& [reason, n] : c["reasons"].items()) {
      EXPECT_FALSE(reason.empty());
      counted += n.get<int>();
    }
    EXPECT_EQ(counted, 3) << c.dump();
  }
  // RGBD_STATUS also carries the monitor's own heartbeats: the 3 malformed ones are rejected.
  EXPECT_EQ(s["channels"]["RGBD_STATUS"]["rejected"].get<int>(), 3);
  const std::string reasons = s.dump();
  for (const char* expected : {"unknown depth encoding 7", "unknown filter mode 9", "unknown label encoding 5",
                               "unknown method 42", "unknown module state 11", "truncated"})
    EXPECT_NE(reasons.find(expected), std::string::npos) << expected << " not in " << reasons;
}

// lcm-logger records the project's messages; lcm-logplayer replays them to a subscriber that
// decodes every one; and the log reads back in-process through the file:// provider too.
TEST(LcmIntegration, LoggerRecordsAndLogplayerReplays) {
  RGBD_REQUIRE_NETNS();
  test::TempDir dir;
  const std::string log = dir.str() + "/run.lcmlog", summary = dir.str() + "/replay.json";
  const test::CommandResult r = test::runInPrivateNetwork(
      "export LCM_DEFAULT_URL='" + kUrl + "'\n"
      // lcm-logger -l URL is broken in 1.3.1 (FACTS.md): the URL comes from the environment.
      "lcm-logger --quiet " + log + " &\nL=$!\nsleep 0.5\n" +
      bin("rgbd-test-publisher") + " --mode all-types\n" + bin("rgbd-test-publisher") +
      " --count 30 --rate 30 --color jpeg --depth zlib\n" + bin("rgbd-test-publisher") + " --mode all-types\n"
      "sleep 0.5\nkill -INT $L\nwait $L\n" +
      bin("rgbd-monitor") + " --quiet --print-period 0 --channels 'RGBD_(FRAME|CLOUD|SEGMENTS|DETECTIONS)' --summary " +
      summary + " &\nM=$!\nsleep 0.5\nlcm-logplayer " + log + "\nsleep 0.5\nkill -INT $M\nwait $M\necho monitor-exit=$?\n");
  ASSERT_NE(r.output.find("monitor-exit=0"), std::string::npos) << r.output;
  ASSERT_TRUE(std::filesystem::exists(log)) << r.output;

  // In-process: every event of the log decodes and validates.
  lcm::LogFile file(log, "r");
  ASSERT_TRUE(file.good());
  std::map<std::string, int> events;
  for (const lcm::LogEvent* e = file.readNextEvent(); e; e = file.readNextEvent()) {
    std::string reason = "not a project channel";
    if (e->channel == "RGBD_FRAME") { frame_t m; reason = decodeAndValidate(e->data, e->datalen, m); }
    else if (e->channel == "RGBD_CLOUD") { point_cloud_t m; reason = decodeAndValidate(e->data, e->datalen, m); }
    else if (e->channel == "RGBD_SEGMENTS") { segment_list_t m; reason = decodeAndValidate(e->data, e->datalen, m); }
    else if (e->channel == "RGBD_DETECTIONS") { detection_list_t m; reason = decodeAndValidate(e->data, e->datalen, m); }
    else if (e->channel == "RGBD_STATUS") { status_t m; reason = decodeAndValidate(e->data, e->datalen, m); }
    EXPECT_EQ(reason, "") << e->channel;
    ++events[e->channel];
  }
  EXPECT_EQ(events["RGBD_FRAME"], 32);
  EXPECT_EQ(events["RGBD_CLOUD"], 2);
  EXPECT_EQ(events["RGBD_SEGMENTS"], 2);
  EXPECT_EQ(events["RGBD_DETECTIONS"], 2);
  EXPECT_GE(events["RGBD_STATUS"], 2);

  // Replayed over udpm: the subscriber decodes every one.
  const json s = readJson(summary);
  ASSERT_TRUE(s["channels"].contains("RGBD_FRAME")) << r.output;
  EXPECT_EQ(s["channels"]["RGBD_FRAME"]["received"].get<int>(), 32);
  EXPECT_EQ(s["channels"]["RGBD_CLOUD"]["received"].get<int>(), 2);
  EXPECT_EQ(s["channels"]["RGBD_SEGMENTS"]["received"].get<int>(), 2);
  EXPECT_EQ(s["channels"]["RGBD_DETECTIONS"]["received"].get<int>(), 2);
  for (const auto& [channel, c] : s["channels"].items()) EXPECT_EQ(c["rejected"].get<int>(), 0) << channel;
}

// lcm-spy, started by the project's launcher under Xvfb with messages flowing, finds the
// project's types and throws nothing.
TEST(LcmIntegration, LcmSpyFindsTheProjectTypes) {
  RGBD_REQUIRE_NETNS();
  if (test::lcmTypesJar().empty() || !std::filesystem::exists(test::lcmTypesJar()))
    GTEST_SKIP() << "no jar of the LCM types was built (no JDK at configure time)";
  if (test::runShell("command -v xvfb-run java").exit_code != 0) GTEST_SKIP() << "xvfb-run or java missing";
  const test::CommandResult r = test::runInPrivateNetwork(
      "export LCM_DEFAULT_URL='" + kUrl + "'\nexport RGBD_LCMTYPES_JAR='" + test::lcmTypesJar() + "'\n"
      "timeout 10 xvfb-run -a " + test::sourceDir() + "/scripts/lcm-spy.sh > spy.log 2>&1 &\nS=$!\nsleep 4\n" +
      bin("rgbd-test-publisher") + " --mode all-types\n" + bin("rgbd-test-publisher") +
      " --count 60 --rate 30 --color jpeg --depth zlib\n" + bin("rgbd-test-publisher") + " --mode all-types\n"
      "wait $S\necho spy-exit=$?\ncat spy.log\n");
  // timeout ends the spy: exit 124 means it was still running, i.e. it had not died.
  EXPECT_NE(r.output.find("spy-exit=124"), std::string::npos) << r.output;
  size_t lcm_files = 0;
  for (const auto& f : std::filesystem::directory_iterator(test::sourceDir() + "/lcmtypes"))
    lcm_files += f.path().extension() == ".lcm";
  EXPECT_NE(r.output.find("Found " + std::to_string(lcm_files) + " LCM types"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("Exception"), std::string::npos) << r.output;
}

// Two hosts joined by a veth pair: frames published on one reach a subscriber on the other
// (ttl=1), and nothing is heard with ttl=0, which keeps traffic on its own host.
TEST(LcmIntegration, FramesCrossBetweenTwoHostsOnlyWithTtl1) {
  RGBD_REQUIRE_NETNS();
  test::TempDir dir;
  for (const std::string ttl : {"1", "0"}) {
    const std::string url = "udpm://239.255.76.67:7667?ttl=" + ttl + "&recv_buf_size=4194304";
    const std::string summary = dir.str() + "/ttl" + ttl + ".json";
    const auto [a, b] = test::runOnTwoHosts(
        "sleep 1\n" + bin("rgbd-test-publisher") + " --lcm-url '" + url + "' --count 60 --rate 30 --color jpeg --depth zlib",
        bin("rgbd-monitor") + " --lcm-url '" + url + "' --quiet --print-period 0 --channels RGBD_FRAME --duration 4 --summary " +
            summary);
    ASSERT_EQ(a.exit_code, 0) << a.output;
    ASSERT_EQ(b.exit_code, 0) << b.output;
    const json s = readJson(summary);
    const int received = s["channels"].contains("RGBD_FRAME") ? s["channels"]["RGBD_FRAME"]["received"].get<int>() : 0;
    std::cout << "[ two hosts ] ttl=" << ttl << ": " << received << " of 60 frames crossed\n";
    if (ttl == "1") EXPECT_GE(received, 59);
    else EXPECT_EQ(received, 0);
  }
}
