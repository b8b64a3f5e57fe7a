// The composite library and the split on the real data (skipped when it is absent).
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <fstream>
#include <set>
#include <unistd.h>

#include "rgbd/capture/frame_source.hpp"
#include "rgbd/composite/paste.hpp"
#include "rgbd/composite/split.hpp"
#include "test_support.hpp"

using namespace rgbd::composite;
namespace fs = std::filesystem;

namespace {

rgbd::RgbdFrame readFrame(const std::string& uri) {
  rgbd::capture::SourceOptions so;
  so.uri = uri;
  auto src = rgbd::capture::openSource(so);
  rgbd::RgbdFrame f;
  EXPECT_TRUE(src->next(f)) << uri;
  return f;
}

std::string configPath() { return rgbd::test::sourceDir() + "/config/composite.yaml"; }

}  // namespace

TEST(RealPlane, FindsTheMosdTable) {
  for (const std::string name : {"mosd/test0.pcd", "mosd/test36.pcd", "mosd-learn/learn5.pcd"}) {
    const std::string path = rgbd::test::sharedDataFile(name);
    if (path.empty()) GTEST_SKIP() << name << " is absent";
    const auto f = readFrame("pcd:" + path);
    std::string why;
    const auto plane = fitSupportPlane(f.depth, f.camera, PlaneFitOptions{}, &why);
    ASSERT_TRUE(plane) << name << ": " << why;
    // The dataset labels the table 1-9 per point: nearly every plane pixel must be table.
    pcl::PointCloud<pcl::PointXYZRGBL> cloud;
    ASSERT_EQ(pcl::io::loadPCDFile(path, cloud), 0);
    ASSERT_EQ(static_cast<int>(cloud.width), f.depth.cols);
    int table = 0;
    for (int v = 0; v < f.depth.rows; ++v)
      for (int u = 0; u < f.depth.cols; ++u)
        if (plane->inliers.at<uint8_t>(v, u)) {
          const uint32_t l = cloud.at(u, v).label;
          table += l >= 1 && l <= 9;
        }
    EXPECT_GT(table, 0.95 * plane->inlier_pixels) << name;
    // The mOSD camera looks down at the table at about 45 deg from ~1 m.
    EXPECT_GT(plane->tilt_deg, 25) << name;
    EXPECT_LT(plane->tilt_deg, 55) << name;
    EXPECT_GT(plane->offset, 0.4) << name;
    EXPECT_LT(plane->offset, 1.3) << name;
  }
}

TEST(RealPlane, FindsTheOfficeFloor) {
  const std::string path = rgbd::test::sharedDataFile("pcl/region_growing_rgb_tutorial.pcd");
  if (path.empty()) GTEST_SKIP() << "the office floor cloud is absent";
  const auto f = readFrame("pcd:" + path);
  std::string why;
  const auto plane = fitSupportPlane(f.depth, f.camera, PlaneFitOptions{}, &why);
  ASSERT_TRUE(plane) << why;
  // The floor: a plane below the camera (a Kinect at 0.5-2 m), most of the lower image.
  EXPECT_LT(plane->tilt_deg, 55);
  EXPECT_GT(plane->offset, 0.5);
  EXPECT_LT(plane->offset, 2.0);
  const cv::Rect bottom(0, 360, 640, 120);
  EXPECT_GT(cv::countNonZero(plane->inliers(bottom)), bottom.area() / 3);
}

TEST(RealComposite, VisibleBoxLabelAboveTheTable) {
  const std::string path = rgbd::test::sharedDataFile("mosd/test10.pcd");
  if (path.empty()) GTEST_SKIP() << "mosd/test10.pcd is absent";
  const SplitConfig cfg = loadSplitConfig(configPath(), rgbd::test::sharedDataDir());
  const auto cutouts = loadCutouts(cfg.instances_csv, cfg.unseen_photos, false);
  const auto f = readFrame("pcd:" + path);
  const auto plane = fitSupportPlane(f.depth, f.camera, PlaneFitOptions{}, nullptr);
  ASSERT_TRUE(plane);
  int hidden_total = 0;
  for (size_t i = 0; i < cutouts.size(); ++i) {
    std::string why;
    const auto c = compositeBackpack(f, *plane, cutouts[i], CompositeOptions{}, 100 + i, &why);
    ASSERT_TRUE(c) << cutouts[i].name << ": " << why;
    EXPECT_EQ(c->placement.box, cv::boundingRect(c->visible));
    EXPECT_GE(c->placement.visible_fraction, 0.4);
    EXPECT_GE(std::min(c->placement.box.width, c->placement.box.height), 12);
    EXPECT_GE(c->placement.distance_m, 0.8);
    int below = 0, hidden_by_farther = 0, shown_behind = 0;
    for (int v = 0; v < 480; ++v)
      for (int u = 0; u < 640; ++u) {
        const float z = c->object_m.at<float>(v, u);
        if (z <= 0) continue;
        const double real = f.depth.at<uint16_t>(v, u) / 1000.0;
        if (c->visible.at<uint8_t>(v, u)) {
          below += plane->height(f.camera.backProject(u, v, z)) < -0.02;
          shown_behind += real > 0 && z > real + 0.05;  // a real surface 5 cm nearer must hide it
        } else {
          ++hidden_total;
          hidden_by_farther += real <= 0 || z < real;  // hidden only by a nearer real surface
        }
      }
    EXPECT_EQ(below, 0) << cutouts[i].name;
    EXPECT_EQ(shown_behind, 0) << cutouts[i].name;
    EXPECT_EQ(hidden_by_farther, 0) << cutouts[i].name;
  }
  EXPECT_GT(hidden_total, 0) << "no composite of the 12 was partly hidden by test10's boxes";
}

TEST(Split, TheYamlIsTheIssuesSplit) {
  if (rgbd::test::sharedDataDir().empty()) GTEST_SKIP() << "the shared data is absent";
  const SplitConfig cfg = loadSplitConfig(configPath(), rgbd::test::sharedDataDir());
  EXPECT_EQ(cfg.train.size(), 33u);
  EXPECT_EQ(cfg.unseen.size(), 10u);  // mosd/test43.pcd is not organized: left out
  for (const auto* list : {&cfg.train, &cfg.unseen})
    for (const auto& b : *list) {
      const std::string first = b.path.substr(0, b.path.find(','));
      EXPECT_TRUE(fs::exists(fs::path(cfg.data_dir) / first)) << b.path;
    }
  const auto train = loadCutouts(cfg.instances_csv, cfg.unseen_photos, false);
  const auto unseen = loadCutouts(cfg.instances_csv, cfg.unseen_photos, true);
  EXPECT_EQ(train.size(), 12u);
  EXPECT_EQ(unseen.size(), 5u);
  std::set<std::string> unseen_found;
  for (const auto& c : unseen) unseen_found.insert(c.photo);
  EXPECT_EQ(unseen_found, cfg.unseen_photos);  // every unseen photo exists
  for (const auto& c : train) EXPECT_EQ(cfg.unseen_photos.count(c.photo), 0u) << c.name;
  EXPECT_EQ(cfg.tiny_unseen_modulus, 5);
  EXPECT_TRUE(tinyImageUnseen("images/n02769748_0.JPEG", 5));
  EXPECT_TRUE(tinyImageUnseen("images/n02769748_15.JPEG", 5));
  EXPECT_FALSE(tinyImageUnseen("images/n02769748_16.JPEG", 5));
  EXPECT_THROW(tinyImageUnseen("images/n02769748.JPEG", 5), std::invalid_argument);
  EXPECT_THROW(tinyImageUnseen("images/n02769748_1x.JPEG", 5), std::invalid_argument);
}

// The validation split (config/composite-validation.yaml) chooses the detector's options: it must
// sit inside the train side of config/composite.yaml, touching no unseen photo or background.
TEST(Split, TheValidationSplitLiesInsideTheTrainSide) {
  if (rgbd::test::sharedDataDir().empty()) GTEST_SKIP() << "the shared data is absent";
  const SplitConfig real = loadSplitConfig(configPath(), rgbd::test::sharedDataDir());
  const SplitConfig val =
      loadSplitConfig(rgbd::test::sourceDir() + "/config/composite-validation.yaml", rgbd::test::sharedDataDir());
  std::set<std::string> real_train, real_unseen;
  for (const auto& b : real.train) real_train.insert(b.path);
  for (const auto& b : real.unseen) real_unseen.insert(b.path);
  for (const auto* list : {&val.train, &val.unseen})
    for (const auto& b : *list) {
      EXPECT_EQ(real_unseen.count(b.path), 0u) << b.path << " is unseen";
      EXPECT_EQ(real_train.count(b.path), 1u) << b.path << " is not on the train side";
    }
  for (const std::string& p : real.unseen_photos) EXPECT_FALSE(val.trainPhoto(p)) << p;
  for (const std::string& p : val.unseen_photos) EXPECT_EQ(real.unseen_photos.count(p), 0u) << p;
  const auto fit = loadCutouts(val.instances_csv, val.unseen_photos, false, val.excluded_photos);
  const auto held = loadCutouts(val.instances_csv, val.unseen_photos, true, val.excluded_photos);
  EXPECT_EQ(fit.size(), 8u);
  EXPECT_EQ(held.size(), 4u);
  for (const auto* list : {&fit, &held})
    for (const auto& c : *list) EXPECT_EQ(real.unseen_photos.count(c.photo), 0u) << c.name;
}

TEST(Split, BadYamlIsRefusedNamingTheFile) {
  const fs::path dir = fs::temp_directory_path() / ("composite_yaml_" + std::to_string(::getpid()));
  fs::create_directories(dir / "config");
  const fs::path yaml = dir / "config" / "c.yaml";
  auto expectThrow = [&](const std::string& text, const std::string& part) {
    std::ofstream(yaml) << text;
    try {
      loadSplitConfig(yaml.string());
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(yaml.string()), std::string::npos) << what;
      EXPECT_NE(what.find(part), std::string::npos) << what;
    }
  };
  expectThrow("backpacks: {instances: a.csv, unseen_photos: []}\n", "data_dir");
  expectThrow("data_dir: d\nbackpacks: {instances: a.csv, unseen_photos: []}\n", "tiny");
  expectThrow("data_dir: d\nbackpacks: {instances: a.csv, unseen_photos: []}\ntiny: {boxes: b, unseen_modulus: 5}\n"
              "backgrounds: {train: [a.pcd], unseen: [a.pcd]}\n", "listed twice");
  expectThrow("data_dir: [d\n", "");
  EXPECT_THROW(loadSplitConfig((dir / "missing.yaml").string()), std::runtime_error);
  // data_dir is relative to the project root, the yaml folder's parent.
  std::ofstream(yaml) << "data_dir: ../data\nbackpacks: {instances: a.csv, unseen_photos: [p]}\n"
                         "tiny: {boxes: b, unseen_modulus: 5}\nbackgrounds: {train: [x/a.pcd], unseen: [b]}\n";
  const SplitConfig c = loadSplitConfig(yaml.string());
  EXPECT_EQ(c.data_dir, (dir.parent_path() / "data").string());
  EXPECT_EQ(c.train.at(0).name, "a");
  EXPECT_EQ(c.train.at(0).uri, "pcd:" + (dir.parent_path() / "data" / "x/a.pcd").string());
  fs::remove_all(dir);
}
