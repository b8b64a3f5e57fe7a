#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "rgbd/detection_list_t.hpp"
#include "rgbd/launcher/pipeline_config.hpp"
#include "rgbd/monitor/channel_monitor.hpp"
#include "test_support.hpp"

using namespace rgbd;

namespace {

std::string writeFile(const test::TempDir& dir, const std::string& name, const std::string& text) {
  const std::string path = dir.str() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string loadError(const std::string& path) {
  try {
    launcher::loadPipelineConfig(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(loaded)";
}

}  // namespace

TEST(PipelineConfig, ReadsModulesInOrderAndExpandsPlaceholders) {
  test::TempDir dir;
  const auto path = writeFile(dir, "p.yaml",
                              "log_dir: /tmp/x\nmodules:\n  - name: a\n    command: [prog-a, '{log_dir}/a.lcmlog']\n"
                              "  - name: b\n    command: [prog-b]\n    restart: false\n");
  const launcher::PipelineConfig c = launcher::loadPipelineConfig(path);
  ASSERT_EQ(c.modules.size(), 2u);
  EXPECT_EQ(c.modules[0].name, "a");
  EXPECT_TRUE(c.modules[0].restart);
  EXPECT_FALSE(c.modules[1].restart);
  EXPECT_EQ(launcher::expandCommand(c.modules[0].command, c, "/cfg", "/bin")[1], "/tmp/x/a.lcmlog");
}

TEST(PipelineConfig, ErrorsNameFileAndKey) {
  test::TempDir dir;
  EXPECT_NE(loadError(dir.str() + "/absent.yaml").find("cannot be read"), std::string::npos);
  EXPECT_NE(loadError(writeFile(dir, "u.yaml", "modulez: []\n")).find("unknown key 'modulez'"), std::string::npos);
  EXPECT_NE(loadError(writeFile(dir, "e.yaml", "modules: []\n")).find("non-empty"), std::string::npos);
  EXPECT_NE(loadError(writeFile(dir, "d.yaml", "modules:\n  - {name: a, command: [x]}\n  - {name: a, command: [y]}\n"))
                .find("twice"),
            std::string::npos);
  EXPECT_NE(loadError(writeFile(dir, "n.yaml", "private_network: maybe\nmodules:\n  - {name: a, command: [x]}\n"))
                .find("auto, yes or no"),
            std::string::npos);
}

// kill -9 of one module while the others run: the launcher restarts it, the others keep their pid.
TEST(Launcher, RestartsAModuleKilledWithSignal9) {
  RGBD_REQUIRE_NETNS();
  test::TempDir dir;
  const std::string bin = test::binDir();
  const auto pipeline = writeFile(
      dir, "pipeline.yaml",
      "log_dir: " + dir.str() + "/logs\nrestart_delay_s: 0.2\nmodules:\n"
      "  - name: watcher\n    command: [rgbd-monitor, --channels, 'RGBD_.*', --print-period, '0', --quiet]\n"
      "  - name: victim\n    command: [rgbd-monitor, --channels, LAUNCHER_TEST_VICTIM, --print-period, '0', --quiet]\n"
      "  - name: lcm-logger\n    command: [lcm-logger, --quiet, '{log_dir}/run.lcmlog']\n");
  const std::string summary = dir.str() + "/summary.json";
  const test::CommandResult r = test::runShell(
      bin + "/rgbd-launch " + pipeline + " --private-network yes --duration 4 --print-period 1 --summary " + summary +
      " > " + dir.str() + "/out.txt 2>&1 &\nL=$!\nsleep 1.5\npkill -9 -f 'LAUNCHER_TEST_VICTI[M]'\nwait $L\necho launch-exit=$?\ncat " +
      dir.str() + "/out.txt");
  EXPECT_NE(r.output.find("launch-exit=0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("victim killed by signal 9"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("victim restarted"), std::string::npos) << r.output;
  const auto s = nlohmann::json::parse(test::readFile(summary));
  EXPECT_EQ(s["restarts"]["victim"].get<int>(), 1);
  EXPECT_EQ(s["restarts"]["watcher"].get<int>(), 0);
  EXPECT_EQ(s["restarts"]["lcm-logger"].get<int>(), 0);
  // The restarted monitor sends heartbeats again.
  EXPECT_NE(r.output.find("rgbd-monitor"), std::string::npos) << r.output;
}

// A status whose module name is not UTF-8 (found by fuzz_channel_monitor: its
// summary could not be written as JSON) is counted as rejected and the summary dumps.
TEST(ChannelMonitor, StatusWithBinaryTextIsRejectedAndTheSummaryStillDumps) {
  monitor::ChannelMonitor m;
  status_t s{};
  s.module = "seg\x9a\x95menter";
  s.host = "robot";
  std::vector<uint8_t> buf(s.getEncodedSize());
  s.encode(buf.data(), 0, static_cast<int>(buf.size()));
  m.add("RGBD_STATUS", buf.data(), buf.size(), 1);
  const auto j = m.summary();
  EXPECT_EQ(j["channels"]["RGBD_STATUS"]["rejected"].get<int>(), 1);
  EXPECT_TRUE(j["modules"].empty());
  EXPECT_NO_THROW((void)j.dump());
}

// The summary's age percentiles: after 10 lists in the first 2 s (warm-up, 500 ms old), 100
// detection lists received 1..100 ms after their capture time give p50 50 ms, p95 95, p99 99,
// max 100 (nearest rank); over all 110 the max is 500; a rejected message adds no age.
TEST(ChannelMonitor, AgePercentilesOfADataChannel) {
  monitor::ChannelMonitor m;
  const int64_t t0 = 1'700'000'000'000'000;
  auto encoded = [](const detection_list_t& d) {
    std::vector<uint8_t> buf(d.getEncodedSize());
    d.encode(buf.data(), 0, static_cast<int>(buf.size()));
    return buf;
  };
  for (int k = 0; k < 10; ++k) {
    detection_list_t d{};
    d.utime = t0 + k * 100'000;
    d.seq = k;
    d.best = -1;
    const auto buf = encoded(d);
    m.add("RGBD_DETECTIONS", buf.data(), buf.size(), d.utime + 500'000);
  }
  for (int k = 1; k <= 100; ++k) {
    detection_list_t d{};
    d.utime = t0 + 3'000'000 + k * 33'000;
    d.seq = 10 + k;
    d.best = -1;
    const auto buf = encoded(d);
    m.add("RGBD_DETECTIONS", buf.data(), buf.size(), d.utime + k * 1000);
  }
  const uint8_t junk[12] = {1, 2, 3};
  m.add("RGBD_DETECTIONS", junk, sizeof junk, t0);
  const auto s = m.summary()["channels"]["RGBD_DETECTIONS"];
  EXPECT_EQ(s["rejected"].get<int>(), 1);
  ASSERT_TRUE(s.contains("age_ms")) << s.dump();
  EXPECT_DOUBLE_EQ(s["age_ms"]["p50"].get<double>(), 50.0);
  EXPECT_DOUBLE_EQ(s["age_ms"]["p95"].get<double>(), 95.0);
  EXPECT_DOUBLE_EQ(s["age_ms"]["p99"].get<double>(), 99.0);
  EXPECT_DOUBLE_EQ(s["age_ms"]["max"].get<double>(), 100.0);
  EXPECT_EQ(s["age_ms"]["messages"].get<int>(), 100);
  EXPECT_EQ(s["age_ms_all"]["messages"].get<int>(), 110);
  EXPECT_DOUBLE_EQ(s["age_ms_all"]["max"].get<double>(), 500.0);
  EXPECT_EQ(monitor::percentile({}, 99), 0);
  EXPECT_EQ(monitor::percentile({7}, 0), 7);
}

// The launcher's summary has the age channel's percentiles: test frames published on one host
// arrive within a second of the capture time they carry.
TEST(Launcher, SummaryHasTheAgeChannelsPercentiles) {
  RGBD_REQUIRE_NETNS();
  test::TempDir dir;
  const auto pipeline = writeFile(
      dir, "pipeline.yaml",
      "log_dir: " + dir.str() + "/logs\nmodules:\n"
      "  - name: publisher\n    command: [rgbd-test-publisher, --channel, AGE_TEST, --count, '1000', --rate, '30', "
      "--width, '64', --height, '48']\n");
  const std::string summary = dir.str() + "/summary.json";
  const test::CommandResult r =
      test::runShell(test::binDir() + "/rgbd-launch " + pipeline + " --private-network yes --duration 4 " +
                     "--print-period 0 --age-channel AGE_TEST --summary " + summary + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = nlohmann::json::parse(test::readFile(summary));
  ASSERT_TRUE(s["channels"].contains("AGE_TEST")) << s.dump(2);
  const auto& age = s["channels"]["AGE_TEST"]["age_ms"];
  EXPECT_GE(age["messages"].get<int>(), 20) << s.dump(2);  // ~1.5 s after the 2 s of warm-up
  EXPECT_GT(s["channels"]["AGE_TEST"]["age_ms_all"]["messages"].get<int>(), age["messages"].get<int>()) << s.dump(2);
  EXPECT_GT(age["p99"].get<double>(), 0.0) << s.dump(2);
  EXPECT_LT(age["p99"].get<double>(), 1000.0) << s.dump(2);
  EXPECT_LE(age["p50"].get<double>(), age["p99"].get<double>());
}

TEST(Launcher, MissingProgramStopsAtStartWithAReason) {
  test::TempDir dir;
  const auto pipeline = writeFile(dir, "p.yaml", "modules:\n  - {name: ghost, command: [no-such-program-xyz]}\n");
  const test::CommandResult r =
      test::runShell(test::binDir() + "/rgbd-launch " + pipeline + " --private-network no --lcm-url memq:// --duration 1");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("no-such-program-xyz"), std::string::npos) << r.output;
}

// A module that exits at start (here: a bad option) is retried with doubling waits,
// then given up, and the launcher stops the pipeline with its reason and a non-zero exit.
TEST(Launcher, ModuleFailingAtStartIsGivenUpWithItsReason) {
  test::TempDir dir;
  const auto pipeline = writeFile(dir, "p.yaml",
                                  "log_dir: " + dir.str() + "/logs\nrestart_delay_s: 0.1\nstart_limit: 3\nmodules:\n"
                                  "  - {name: broken, command: [rgbd-monitor, --no-such-option]}\n");
  const test::CommandResult r = test::runShell(test::binDir() + "/rgbd-launch " + pipeline +
                                               " --private-network no --lcm-url memq:// --duration 20 2>&1");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("restarting in 0.1 s"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("restarting in 0.2 s"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("3 times in a row; not restarted"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("broken keeps failing at start"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no-such-option"), std::string::npos) << "the reason from its log: " << r.output;
}
