// rgbd-synth as a program: the TUM folder it writes is readable by common's
// SequenceFolder with the right camera, frames and labels; bad input fails cleanly.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <filesystem>

#include "rgbd/frame_codec.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/sequence_folder.hpp"
#include "rgbd/synth/generator.hpp"
#include "test_support.hpp"

using namespace rgbd;
using rgbd::test::runShell;
using rgbd::test::TempDir;

namespace {
std::string synthBin() { return rgbd::test::binDir() + "/rgbd-synth"; }
}  // namespace

TEST(SynthProgram, WritesATumFolderThatSequenceFolderReads) {
  TempDir tmp;
  const std::string out = tmp.str() + "/seg09-floor";
  const auto r = runShell(synthBin() + " --preset seg09-floor --frames 3 --seed 5 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const SequenceFolder folder = SequenceFolder::open(out);
  EXPECT_EQ(folder.name(), "seg09-floor");
  ASSERT_EQ(folder.size(), 3u);
  EXPECT_EQ(folder.camera().fx, 525.0);
  EXPECT_EQ(folder.camera().fy, 525.0);
  EXPECT_EQ(folder.camera().cx, 319.5);
  EXPECT_EQ(folder.camera().cy, 239.5);
  EXPECT_EQ(folder.camera().width, 640);
  EXPECT_EQ(folder.camera().height, 480);
  EXPECT_EQ(folder.depthScale(), 5000.0);
  ASSERT_TRUE(folder.hasLabels());
  // The same frames, labels and pixels as the library makes in-process.
  synth::SequenceSpec spec = synth::preset("seg09-floor");
  spec.frames = 3;
  const synth::SequenceGenerator gen(spec, 5);
  for (size_t i = 0; i < folder.size(); ++i) {
    const synth::SynthFrame expected = gen.render(static_cast<int>(i));
    EXPECT_NEAR(folder.timestamp(i), expected.frame.utime * 1e-6, 1e-6);
    ASSERT_EQ(folder.labels(i).size(), expected.labels.size());
    for (size_t k = 0; k < expected.labels.size(); ++k) {
      EXPECT_EQ(folder.labels(i)[k].box, expected.labels[k].box);
      EXPECT_EQ(folder.labels(i)[k].label, "backpack");
    }
    const RgbdFrame loaded = folder.load(i);
    EXPECT_EQ(cv::norm(loaded.color, expected.frame.color, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(loaded.depth, expected.frame.depth, cv::NORM_INF), 0);  // mm * 5 is exact
  }
}

TEST(SynthProgram, SuiteWritesThirteenFoldersAndAnLcmLog) {
  TempDir tmp;
  const std::string log = tmp.str() + "/synth.lcmlog";
  const auto r = runShell(synthBin() + " --suite --frames 1 --out " + tmp.str() + "/suite --lcm-log " + log);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  int folders = 0;
  for (const auto& e : std::filesystem::directory_iterator(tmp.str() + "/suite")) {
    SequenceFolder::open(e.path().string());
    ++folders;
  }
  EXPECT_EQ(folders, 13);
  lcm::LogFile file(log, "r");
  ASSERT_TRUE(file.good());
  int events = 0;
  while (const lcm::LogEvent* ev = file.readNextEvent()) {
    EXPECT_EQ(ev->channel, "RGBD_FRAME");
    frame_t msg;
    ASSERT_GT(msg.decode(ev->data, 0, ev->datalen), 0);
    const RgbdFrame f = decodeFrame(msg);
    EXPECT_EQ(f.color.cols, 640);
    EXPECT_EQ(f.depth.rows, 480);
    EXPECT_EQ(f.seq, events);
    ++events;
  }
  EXPECT_EQ(events, 13);
}

TEST(SynthProgram, BadInputGivesAOneLineErrorAndNonZeroExit) {
  TempDir tmp;
  auto r = runShell(synthBin() + " --preset nope --out " + tmp.str() + "/x");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("unknown preset 'nope'"), std::string::npos) << r.output;
  r = runShell(synthBin() + " --out " + tmp.str() + "/x");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--preset"), std::string::npos) << r.output;
  r = runShell(synthBin() + " --preset seg01-far --out " + tmp.str() + "/x --texture /nonexistent.png");
  EXPECT_NE(r.exit_code, 0);
  r = runShell(synthBin() + " --preset seg01-far --frames 0 --out " + tmp.str() + "/x");
  EXPECT_NE(r.exit_code, 0);
  r = runShell(synthBin() + " --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("--suite"), std::string::npos);
  r = runShell(synthBin() + " --list");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("seg13-empty"), std::string::npos);
}
