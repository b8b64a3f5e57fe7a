// rgbd-teach: a model of one object from its photo, found in real backgrounds it did not
// learn from; and its one-line errors on bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>

#include "test_support.hpp"

namespace {

std::string teach() { return rgbd::test::binDir() + "/rgbd-teach"; }

// The shipped prototype photo (no mask: GrabCut cuts it out) pasted into the train backgrounds of
// config/composite.yaml; every 4th background is held out, so the check's frames (composites and
// bare frames) come from backgrounds that neither the templates nor the threshold saw. The issue's
// targets: found in >= 0.8 of them, <= 0.1 false positives per frame without the object. The
// saved model, evaluated again by rgbd-train-detector --evaluate, gives the same counts.
TEST(Teach, PrototypePhotoIsFoundInHeldOutRealBackgrounds) {
  RGBD_REQUIRE_SHARED_DATA(photo, "prototypes/imagenet_backpack.jpg");
  RGBD_REQUIRE_SHARED_DATA(learn1, "mosd-learn/learn1.pcd");
  rgbd::test::TempDir dir;
  const std::string model = dir.str() + "/proto.json";
  const std::string src = rgbd::test::sourceDir();
  const auto r = rgbd::test::runShell(teach() + " --name backpack --photo " + photo + " --out " + model +
                                      " --split-config " + src + "/config/composite.yaml --data-dir " +
                                      rgbd::test::sharedDataDir() + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::smatch m;
  const std::regex check(
      R"(check: backpack found in (\d+) of (\d+) frames \(([0-9.]+)\), false positives in (\d+) of (\d+) frames)");
  ASSERT_TRUE(std::regex_search(r.output, m, check)) << r.output;
  const int found = std::stoi(m[1]), labelled = std::stoi(m[2]), fp = std::stoi(m[4]), empty = std::stoi(m[5]);
  EXPECT_GE(labelled, 30) << r.output;
  EXPECT_GE(empty, 10) << r.output;
  EXPECT_GE(found, 0.8 * labelled) << r.output;
  EXPECT_LE(fp, 0.1 * empty) << r.output;
  ASSERT_TRUE(std::filesystem::exists(dir.str() + "/proto.work/masks/imagenet_backpack.png"));

  const auto e = rgbd::test::runShell(rgbd::test::binDir() + "/rgbd-train-detector --evaluate " + model + " " +
                                      dir.str() + "/proto.work/check/* 2>&1");
  ASSERT_EQ(e.exit_code, 0) << e.output;
  std::smatch row;
  ASSERT_TRUE(std::regex_search(e.output, row, std::regex(R"(\| all \| (\d+) \| [0-9.]+ \| (\d+) \|)"))) << e.output;
  EXPECT_EQ(std::stoi(row[1]), labelled) << e.output;
  EXPECT_EQ(std::stoi(row[2]), empty) << e.output;
}

// Bad input stops at the start with one line naming the problem and the input.
TEST(Teach, BadInputStopsWithAOneLineReason) {
  rgbd::test::TempDir dir;
  const std::string not_image = dir.str() + "/notes.jpg", photo = dir.str() + "/photo.png",
                    small_mask = dir.str() + "/mask.png", blank = dir.str() + "/blank.png";
  std::ofstream(not_image) << "not a jpeg\n";
  cv::Mat img(120, 100, CV_8UC3, cv::Scalar(40, 90, 160));
  cv::rectangle(img, cv::Rect(20, 20, 60, 80), cv::Scalar(200, 30, 30), cv::FILLED);
  cv::imwrite(photo, img);
  cv::imwrite(small_mask, cv::Mat(60, 50, CV_8UC1, cv::Scalar(255)));
  cv::imwrite(blank, cv::Mat(120, 100, CV_8UC1, cv::Scalar(0)));
  const std::string out = " --out " + dir.str() + "/m.json --background " + dir.str() + " 2>&1";
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"--name x --photo " + not_image, "photo " + not_image + ": cannot be read as an image"},
      {"--name x --photo " + photo + " --mask " + small_mask, "mask " + small_mask + " is 50x60, its photo"},
      {"--name x --photo " + photo + " --mask " + blank, "the object's mask is 0x0 px"},
      {"--name x --photo " + photo + " --mask " + blank + " --mask " + blank, "2 masks for 1 photos"},
      {"--name x --photo " + photo + " --min-height 0.6 --max-height 0.5", "--min-height 0.6 is above --max-height"},
      {"--name x --photo " + dir.str() + "/missing.jpg", "missing.jpg"},
      {"--photo " + photo, "--name is required"},
  };
  for (const Case& c : cases) {
    const auto r = rgbd::test::runShell(teach() + " " + c.args + out);
    EXPECT_NE(r.exit_code, 0) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_EQ(r.output.find("terminate"), std::string::npos) << r.output;
  }
}

}  // namespace
