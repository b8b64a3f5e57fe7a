// The rgbd-composite program: output layout, determinism, one-line errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "rgbd/composite/cutout.hpp"
#include "rgbd/sequence_folder.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using rgbd::test::runShell;

namespace {

std::string bin() { return rgbd::test::binDir() + "/rgbd-composite"; }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A temporary project root with config/c.yaml: two train backgrounds of the real data.
struct SmallConfig {
  static inline int count = 0;
  fs::path root = fs::temp_directory_path() /
                  ("composite_prog_" + std::to_string(::getpid()) + "_" + std::to_string(count++));
  fs::path yaml = root / "config" / "c.yaml";
  explicit SmallConfig(const std::string& train = "[mosd/test0.pcd, {path: pcl/grabber_sequences/tiff, name: tiff}]") {
    fs::create_directories(root / "config");
    std::ofstream(yaml) << "data_dir: " << rgbd::test::sharedDataDir() << "\n"
                        << "backpacks: {instances: backpacks/instances.csv, unseen_photos: [coco128_000000000257]}\n"
                        << "tiny: {boxes: backpacks-32px/boxes.csv, unseen_modulus: 5}\n"
                        << "backgrounds: {train: " << train << ", unseen: [mosd/test36.pcd]}\n";
  }
  ~SmallConfig() { fs::remove_all(root); }
};

}  // namespace

TEST(Program, WritesLabelledSequencesAndTheSameBytesTwice) {
  if (rgbd::test::sharedDataDir().empty()) GTEST_SKIP() << "the shared data is absent";
  SmallConfig cfg;
  const std::string cmd = bin() + " --config " + cfg.yaml.string() + " --frames-per-background 4 --seed 3 --out ";
  const auto a = runShell(cmd + (cfg.root / "a").string() + " 2>&1");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const auto b = runShell(cmd + (cfg.root / "b").string() + " 2>&1");
  ASSERT_EQ(b.exit_code, 0) << b.output;
  EXPECT_NE(a.output.find("test0: 4 with a backpack, 1 without"), std::string::npos) << a.output;
  EXPECT_NE(a.output.find("total (train): 2 sequences"), std::string::npos) << a.output;
  for (const std::string seq : {"test0", "tiff"}) {
    const auto s = rgbd::SequenceFolder::open((cfg.root / "a" / seq).string());
    ASSERT_EQ(s.size(), 5u) << seq;
    int labelled = 0;
    for (size_t i = 0; i < s.size(); ++i) {
      labelled += !s.labels(i).empty();
      for (const auto& l : s.labels(i)) EXPECT_EQ(l.label, "backpack");
    }
    EXPECT_EQ(labelled, 4) << seq;
    // The frame without a backpack is the bare real frame.
    const auto bare = s.load(4);
    EXPECT_EQ(bare.color.size(), cv::Size(640, 480));
    EXPECT_TRUE(fs::exists(cfg.root / "a" / seq / "composites.csv"));
    for (const auto& e : fs::recursive_directory_iterator(cfg.root / "a" / seq)) {
      if (!e.is_regular_file()) continue;
      const fs::path other = cfg.root / "b" / fs::relative(e.path(), cfg.root / "a");
      EXPECT_EQ(slurp(e.path()), slurp(other)) << e.path();
    }
  }
  // Another seed, other frames.
  const auto c = runShell(bin() + " --config " + cfg.yaml.string() + " --frames-per-background 4 --seed 4 --out " +
                          (cfg.root / "c").string() + " 2>&1");
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_NE(slurp(cfg.root / "a/test0/composites.csv"), slurp(cfg.root / "c/test0/composites.csv"));
}

TEST(Program, BadInputsGiveOneLineAndExit1) {
  SmallConfig cfg;
  auto oneLineFailure = [](const std::string& cmd, const std::string& part) {
    const auto r = runShell(cmd + " 2>&1");
    EXPECT_EQ(r.exit_code, 1) << cmd << "\n" << r.output;
    EXPECT_NE(r.output.find(part), std::string::npos) << r.output;
    EXPECT_LE(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  };
  const std::string out = " --out " + (cfg.root / "o").string();
  oneLineFailure(bin() + " --config " + cfg.yaml.string() + " --data-dir /nonexistent/data" + out,
                 "/nonexistent/data");
  oneLineFailure(bin() + " --config " + (cfg.root / "none.yaml").string() + out, "none.yaml");
  std::ofstream(cfg.root / "config" / "bad.yaml") << "data_dir: [x\n";
  oneLineFailure(bin() + " --config " + (cfg.root / "config" / "bad.yaml").string() + out, "bad.yaml");
  EXPECT_NE(runShell(bin() + " --split nope 2>&1").exit_code, 0);
  const auto help = runShell(bin() + " --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("--frames-per-background"), std::string::npos);
  if (rgbd::test::sharedDataDir().empty()) return;
  SmallConfig missing("[mosd/test999.pcd]");
  oneLineFailure(bin() + " --config " + missing.yaml.string() + out, "test999");
}

// instances.csv rows (the composites' and the trainer's one reader): paths against the file's
// folder, the box with its max corner exclusive, and one line naming the file and line on a bad row.
TEST(Instances, RowsAndTheirErrors) {
  rgbd::test::TempDir dir;
  std::ofstream(dir.str() + "/instances.csv") << "image,mask,x_min,y_min,x_max,y_max,mask_pixels\n"
                                              << "images/a.jpg,masks/a_1.png,10,20,40,80,5\n\n"
                                              << "images/b.jpg,masks/b_2.png,1,2,3,4,5\n";
  const auto rows = rgbd::composite::readInstances(dir.str() + "/instances.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].image, dir.str() + "/images/a.jpg");
  EXPECT_EQ(rows[0].mask, dir.str() + "/masks/a_1.png");
  EXPECT_EQ(rows[0].box, cv::Rect(10, 20, 30, 60));
  EXPECT_EQ(rgbd::composite::photoStem(rows[1].image), "b");
  auto errorOf = [&](const std::string& text) {
    std::ofstream(dir.str() + "/bad.csv") << "image,mask,x_min,y_min,x_max,y_max\n" << text;
    try {
      rgbd::composite::readInstances(dir.str() + "/bad.csv");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(errorOf("images/a.jpg,masks/a.png,1,2\n").find("bad.csv:2: expected image,mask"), std::string::npos);
  EXPECT_NE(errorOf("images/a.jpg,masks/a.png,1,two,3,4\n").find("'two' is not a number"), std::string::npos);
  EXPECT_NE(errorOf("images/a.jpg,masks/a.png,1,2x,3,4\n").find("'2x' is not a number"), std::string::npos);
  EXPECT_THROW(rgbd::composite::readInstances(dir.str() + "/missing.csv"), std::runtime_error);
}
