#include <gtest/gtest.h>
#include <unistd.h>

#include "rgbd/pipeline_bench/pipeline_bench.hpp"

using namespace rgbd::bench;

TEST(Percentiles, NearestRankOfOneToHundred) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);
  const Percentiles p = percentiles(v);
  EXPECT_EQ(p.p50, 50);
  EXPECT_EQ(p.p95, 95);
  EXPECT_EQ(p.p99, 99);
  EXPECT_EQ(p.max, 100);
  EXPECT_DOUBLE_EQ(p.mean, 50.5);
  EXPECT_EQ(p.n, 100u);
  EXPECT_TRUE(std::isnan(percentiles({}).p50));
}

TEST(StageTimes, LatenciesPerStageEndToEndAndDrops) {
  StageTimes t({"F", "C", "D"});
  // 10 frames 33 ms apart; stage F->C takes 5 ms, C->D 10 ms; capture 2 ms before F arrives.
  for (int seq = 0; seq < 10; ++seq) {
    const int64_t f = 1000000 + seq * 33000;
    t.add("F", seq, f - 2000, f);
    t.add("C", seq, f - 2000, f + 5000);
    if (seq != 7) t.add("D", seq, f - 2000, f + 15000);  // frame 7 lost after C
  }
  const auto j = t.summary(1000000, 1000000 + 10 * 33000);
  EXPECT_EQ(j["frames"].get<int>(), 10);
  EXPECT_EQ(j["dropped"].get<int>(), 1);
  EXPECT_DOUBLE_EQ(j["stages"]["F -> C"]["p50_ms"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(j["stages"]["C -> D"]["p99_ms"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(j["end_to_end"]["p50_ms"].get<double>(), 17.0);
  EXPECT_EQ(j["end_to_end"]["n"].get<int>(), 9);
  // Frames outside the window do not count.
  EXPECT_EQ(t.summary(1000000 + 5 * 33000, 1000000 + 10 * 33000)["frames"].get<int>(), 5);
}

TEST(ProcessSample, ReadsThisProcess) {
  volatile double x = 0;
  for (int i = 0; i < 20000000; ++i) x = x + i;  // burn some CPU so it is measurable
  const ProcessSample s = sampleProcess(getpid());
  ASSERT_TRUE(s.ok);
  EXPECT_GT(s.cpu_seconds, 0.0);
  EXPECT_GT(s.rss_mb, 1.0);
  EXPECT_FALSE(sampleProcess(999999999).ok);
}

TEST(PeekStamp, ReadsUtimeAndSeqAfterTheFingerprint) {
  uint8_t buf[24] = {0};
  buf[15] = 7;  // utime = 7
  buf[23] = 3;  // seq = 3
  int64_t utime, seq;
  ASSERT_TRUE(peekStamp(buf, sizeof(buf), utime, seq));
  EXPECT_EQ(utime, 7);
  EXPECT_EQ(seq, 3);
  EXPECT_FALSE(peekStamp(buf, 10, utime, seq));
}

TEST(Tables, SideBySideHasOneColumnPerRunAndTheMeasures) {
  StageTimes t({"F", "C", "D"});
  for (int seq = 0; seq < 10; ++seq) {
    const int64_t f = 1000000 + seq * 33000;
    t.add("F", seq, f - 2000, f);
    t.add("C", seq, f - 2000, f + 5000);
    t.add("D", seq, f - 2000, f + 15000);
  }
  nlohmann::json fast = {{"mode", "fast"}, {"rate", "30 Hz"}, {"result", t.summary(1000000, 1330000)},
                         {"load_start", 1.5}, {"load_end", 2.0},
                         {"processes", {{"cloud-filter", {{"cpu_percent", 12.0}, {"cpu_ms_per_message", 4.0}, {"rss_mb_max", 90.0}}}}}};
  nlohmann::json paper = fast;
  paper["mode"] = "paper";
  paper["processes"] = nlohmann::json::object();  // a run without samples still gives a table
  const std::string table = sideBySideTable(nlohmann::json::array({fast, paper}));
  EXPECT_NE(table.find("| measure | fast, 30 Hz | paper, 30 Hz |"), std::string::npos) << table;
  EXPECT_NE(table.find("| end to end p50 / p95 / p99 ms | 17.0 / 17.0 / 17.0 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| F -> C p50 / p95 / p99 ms | 5.0 / 5.0 / 5.0 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| cloud-filter CPU ms per message out | 4.0 | - |"), std::string::npos) << table;
  EXPECT_NE(table.find("| load average (1 min) at start / end | 1.5 / 2.0 |"), std::string::npos) << table;
  EXPECT_NE(markdownTable(nlohmann::json::array({fast})).find("| fast | 30 Hz |"), std::string::npos);
}

TEST(Tables, CpuMsPerMessage) {
  EXPECT_DOUBLE_EQ(cpuMsPerMessage(0.5, 100), 5.0);
  EXPECT_TRUE(std::isnan(cpuMsPerMessage(0.5, 0)));
  EXPECT_GT(loadAverage1(), -1.0);
}
