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
#include "rgbd/composite/cutout.hpp"
#include "rgbd/composite/paste.hpp"
#include "rgbd/composite/sequence.hpp"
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
  // 33 + 10 as in issue #15, and the rooms of issue #32 split by room: 5 train (7 entries), 4 unseen.
  EXPECT_EQ(cfg.train.size(), 33u + 7u);
  EXPECT_EQ(cfg.unseen.size(), 10u + 4u);  // mosd/test43.pcd is not organized: left out
  for (const auto* list : {&cfg.train, &cfg.unseen})
    for (const auto& b : *list)
      for (size_t start = 0; start < b.path.size();) {  // every file of every pair
        const size_t end = std::min(b.path.find(';', start), b.path.size());
        const std::string pair = b.path.substr(start, end - start);
        for (const std::string& f : {pair.substr(0, pair.find(',')), pair.substr(pair.find(',') + 1)})
          EXPECT_TRUE(fs::exists(fs::path(cfg.data_dir) / f)) << f;
        start = end + 1;
      }
  // No room on both sides (the rooms' READMEs): the lounge's two frames and NYU's storage room
  // (001, 003) train, the kitchen's 20 views and NYU's boiler room (002) unseen; each SUN frame a room.
  const auto side = [&](const std::string& file) {
    for (const auto& b : cfg.train)
      if (b.path.find(file) != std::string::npos) return std::string("train");
    for (const auto& b : cfg.unseen)
      if (b.path.find(file) != std::string::npos) return std::string("unseen");
    return std::string("none");
  };
  EXPECT_EQ(side("tui-nicr-kinect2-lounge/rgb/001"), "train");
  EXPECT_EQ(side("tui-nicr-kinect2-lounge/rgb/002"), "train");
  EXPECT_EQ(side("nyu-metric3d-demo/rgb/001"), "train");
  EXPECT_EQ(side("nyu-metric3d-demo/rgb/003"), "train");
  EXPECT_EQ(side("nyu-metric3d-demo/rgb/002"), "unseen");
  for (int i = 1; i <= 20; ++i) {
    char f[64];
    std::snprintf(f, sizeof f, "7scenes-redkitchen-tsdf/rgb/%03d", i);
    EXPECT_EQ(side(f), "unseen") << f;
  }
  EXPECT_EQ(side("sunrgbd-samples/rgb/005"), "none");  // no depth
  EXPECT_EQ(side("sunrgbd-samples/rgb/006"), "none");  // a probable backpack without a label
  EXPECT_EQ(cfg.unseen_prototypes.size(), 1u);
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

// The rooms' image pairs: their intrinsics, a room of several frames, negatives of every frame.
TEST(Split, RoomsAreImagePairsWithTheirIntrinsics) {
  if (rgbd::test::sharedDataDir().empty()) GTEST_SKIP() << "the shared data is absent";
  const SplitConfig cfg = loadSplitConfig(configPath(), rgbd::test::sharedDataDir());
  const auto find = [&](const std::vector<Background>& list, const std::string& name) -> const Background* {
    for (const auto& b : list)
      if (b.name == name) return &b;
    return nullptr;
  };
  const Background* kitchen = find(cfg.unseen, "7scenes-kitchen");
  ASSERT_NE(kitchen, nullptr);
  EXPECT_TRUE(kitchen->all_negatives);
  ASSERT_TRUE(kitchen->camera.has_value());
  EXPECT_DOUBLE_EQ(kitchen->camera->fx, 585);
  const auto frames = readBackgroundFrames(*kitchen);
  ASSERT_EQ(frames.size(), 20u);
  EXPECT_DOUBLE_EQ(frames[7].camera.cx, 320);
  EXPECT_EQ(frames[7].depth.at<uint16_t>(240, 320) > 0, true);  // mm, as the pair says
  const Background* lounge = find(cfg.train, "lounge-kv2-1440");
  ASSERT_NE(lounge, nullptr);
  const auto big = readBackgroundFrames(*lounge);  // 1440x1080 at scale 0.5
  ASSERT_EQ(big.size(), 1u);
  EXPECT_EQ(big[0].color.size(), cv::Size(720, 540));
  EXPECT_EQ(big[0].depth.size(), cv::Size(720, 540));
  EXPECT_DOUBLE_EQ(big[0].camera.fx, 530);
  EXPECT_DOUBLE_EQ(big[0].camera.cx, 359.75);  // pixel centres stay centres: (720 + 0.5) / 2 - 0.5
}

// The backpacks the networks never saw: the 32-px photos, cut out by GrabCut inside their box,
// and the prototype photo.
TEST(Cutouts, TinyPhotosAndThePrototypeAreCutOut) {
  if (rgbd::test::sharedDataDir().empty()) GTEST_SKIP() << "the shared data is absent";
  const SplitConfig cfg = loadSplitConfig(configPath(), rgbd::test::sharedDataDir());
  const auto unseen = loadTinyCutouts(cfg.tiny_boxes_csv, cfg.tiny_unseen_modulus, true, cfg.tiny_min_side);
  const auto train = loadTinyCutouts(cfg.tiny_boxes_csv, cfg.tiny_unseen_modulus, false, cfg.tiny_min_side);
  // 100 unseen and 400 train photos; a box under 20 px or a poor GrabCut leaves some out.
  EXPECT_GT(unseen.size(), 40u);
  EXPECT_LT(unseen.size(), 100u);
  EXPECT_GT(train.size(), 4 * 40u);
  for (const auto& c : unseen) {
    EXPECT_TRUE(tinyImageUnseen(c.name + ".JPEG", 5)) << c.name;
    EXPECT_EQ(c.resolution, 4.0);
    EXPECT_EQ(c.rgb.size(), c.mask.size());
    EXPECT_GE(std::min(c.mask.cols, c.mask.rows), 4 * 20 / 2) << c.name;  // at least half the box's side
  }
  for (const auto& c : train) EXPECT_FALSE(tinyImageUnseen(c.name + ".JPEG", 5)) << c.name;
  const BackpackCutout proto = photoCutout(cfg.unseen_prototypes.at(0));
  EXPECT_EQ(proto.photo, "imagenet_backpack");
  EXPECT_GT(cv::countNonZero(proto.mask), 0.2 * 375 * 500);  // the bag fills the photo's middle
  EXPECT_THROW(photoCutout("/nonexistent.jpg"), std::runtime_error);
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
  const std::string head = "data_dir: d\nbackpacks: {instances: a.csv, unseen_photos: []}\ntiny: {boxes: b, unseen_modulus: 5}\n";
  expectThrow(head + "backgrounds: {train: [{path: \"c.png,d.png\", fx: 500}], unseen: []}\n", "fx needs fy, cx and cy");
  expectThrow(head + "backgrounds: {train: [{path: \"c.png,d.png\", scale: 2}], unseen: []}\n", "scale must be in (0, 1]");
  expectThrow(head + "backgrounds: {train: [{path: \"c.png,d.png\", negatives: 3}], unseen: []}\n", "negatives is 'all'");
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
