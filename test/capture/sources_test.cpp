// The file readers on real frames (../shared/data): values of chosen pixels are
// checked against what the files hold, decoded independently of the reader.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>

#include "rgbd/capture/sources.hpp"
#include "rgbd/pcd_frame.hpp"
#include "test_support.hpp"

using namespace rgbd;
using namespace rgbd::capture;
using rgbd::test::TempDir;
namespace fs = std::filesystem;

namespace {

const std::vector<cv::Point> kPixels = {{0, 0}, {320, 240}, {100, 400}, {600, 50}, {639, 479}, {213, 77}};

std::string errorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const SourceError& e) {
    return e.what();
  }
  return "";
}

/// The reason rgbd::loadPcdFrame (common/, not a source) gives for refusing a file.
std::string pcdErrorOf(const std::string& path) {
  try {
    loadPcdFrame(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ImagePair, TumFrameDepthInMillimetres) {
  RGBD_REQUIRE_SHARED_DATA(color, "tum/TUM_color.png");
  RGBD_REQUIRE_SHARED_DATA(depth, "tum/TUM_depth.png");
  SourceOptions o;
  o.uri = "pair:" + color + "," + depth;
  o.depth_units_per_metre = 5000.0;
  auto source = openSource(o);
  RgbdFrame f;
  ASSERT_TRUE(source->next(f));
  const cv::Mat raw = cv::imread(depth, cv::IMREAD_ANYDEPTH);
  const cv::Mat bgr = cv::imread(color, cv::IMREAD_COLOR);
  ASSERT_EQ(f.depth.size(), raw.size());
  int nonzero = 0;
  for (const cv::Point& p : kPixels) {
    const int expect = static_cast<int>(std::lround(raw.at<uint16_t>(p) / 5.0));
    EXPECT_NEAR(f.depth.at<uint16_t>(p), expect, 1) << p;  // 1 mm: depthToMillimetres rounding
    nonzero += expect > 0;
    const cv::Vec3b b = bgr.at<cv::Vec3b>(p), rgb = f.color.at<cv::Vec3b>(p);
    EXPECT_EQ(rgb, cv::Vec3b(b[2], b[1], b[0])) << p;
  }
  EXPECT_GT(nonzero, 2);
  EXPECT_EQ(f.camera.width, 640);
  EXPECT_DOUBLE_EQ(f.camera.fx, 525.0);
  EXPECT_FALSE(source->next(f));  // one pair, no loop
}

TEST(ImagePair, PclGrabberTiffsWithTheirTimestamps) {
  RGBD_REQUIRE_SHARED_DATA(dir, "pcl/grabber_sequences/tiff");
  SourceOptions o;
  o.uri = "pairs:" + dir;
  auto source = openSource(o);
  std::vector<int64_t> times;
  RgbdFrame f;
  while (source->next(f)) {
    times.push_back(f.utime);
    EXPECT_EQ(f.color.size(), cv::Size(640, 480));
    EXPECT_GT(cv::countNonZero(f.depth), 640 * 480 / 2);
  }
  ASSERT_EQ(times.size(), 3u);
  // frame_20121214T142255.814212 -> 2012-12-14 14:22:55.814212 UTC
  EXPECT_EQ(times[0], 1355494975814212);
  EXPECT_EQ(times[1] - times[0], 254471);
  EXPECT_EQ(times[2] - times[1], 263712);
}

TEST(ImagePair, LoopContinuesTheClock) {
  RGBD_REQUIRE_SHARED_DATA(dir, "pcl/grabber_sequences/tiff");
  SourceOptions o;
  o.uri = "pairs:" + dir;
  o.loop = true;
  auto source = openSource(o);
  RgbdFrame f;
  int64_t last = 0;
  for (int i = 0; i < 7; ++i) {
    ASSERT_TRUE(source->next(f));
    EXPECT_GT(f.utime, last);
    EXPECT_EQ(f.seq, i);
    last = f.utime;
  }
}

TEST(Nyu, DisparityFormulaOnTheRawLittleEndianValues) {
  RGBD_REQUIRE_SHARED_DATA(color, "nyu/NYU_color.ppm");
  RGBD_REQUIRE_SHARED_DATA(depth, "nyu/NYU_depth.pgm");
  SourceOptions o;
  o.uri = "nyu:" + color + "," + depth;
  auto source = openSource(o);
  RgbdFrame f;
  ASSERT_TRUE(source->next(f));
  // Read the PGM by hand: header, then width*height little-endian uint16.
  std::ifstream in(depth, std::ios::binary);
  std::string magic;
  int w = 0, h = 0, maxval = 0;
  in >> magic >> w >> h >> maxval;
  in.get();
  std::vector<uint16_t> raw(static_cast<size_t>(w) * h);
  in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(raw.size() * 2));
  ASSERT_TRUE(in) << "short PGM";
  ASSERT_EQ(f.depth.cols, w);
  int valid = 0;
  for (const cv::Point& p : kPixels) {
    const uint16_t r = raw[static_cast<size_t>(p.y) * w + p.x];
    const double metres = 351.3 / (1092.5 - r);
    const int expect = (r < 1084 && metres > 0 && metres <= 20) ? static_cast<int>(std::lround(metres * 1000)) : 0;
    EXPECT_EQ(f.depth.at<uint16_t>(p), expect) << p << " raw " << r;
    valid += expect > 0;
  }
  EXPECT_GE(valid, 3);
  // A basement room: most readings between 0.5 and 10 m.
  cv::Mat in_range = (f.depth > 500) & (f.depth < 10000);
  EXPECT_GT(cv::countNonZero(in_range), w * h / 2);
  EXPECT_NEAR(f.camera.fx, 518.86, 0.01);
}

TEST(Pcd, OrganizedCloudDepthColourAndEstimatedIntrinsics) {
  RGBD_REQUIRE_SHARED_DATA(path, "pcl/milk_cartoon_all_small_clorox.pcd");
  pcl::PointCloud<pcl::PointXYZRGBA> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(path, cloud), 0);
  SourceOptions o;
  o.uri = path;  // bare .pcd path
  auto source = openSource(o);
  RgbdFrame f;
  ASSERT_TRUE(source->next(f));
  ASSERT_EQ(f.depth.cols, static_cast<int>(cloud.width));
  int valid = 0;
  for (const cv::Point& p : kPixels) {
    const auto& q = cloud.at(p.x, p.y);
    const int expect = std::isfinite(q.z) ? static_cast<int>(std::lround(q.z * 1000)) : 0;
    EXPECT_EQ(f.depth.at<uint16_t>(p), expect) << p;
    EXPECT_EQ(f.color.at<cv::Vec3b>(p), cv::Vec3b(q.r, q.g, q.b)) << p;
    valid += expect > 0;
  }
  EXPECT_GE(valid, 2);
  // The README gives fx=fy=525, cx=319.5, cy=239.5 for this cloud.
  EXPECT_NEAR(f.camera.fx, 525.0, 5.0);
  EXPECT_NEAR(f.camera.fy, 525.0, 5.0);
  EXPECT_NEAR(f.camera.cx, 319.5, 3.0);
  EXPECT_NEAR(f.camera.cy, 239.5, 3.0);
}

// A cloud with points only (no rgb, no label field): grey colour, depth in mm, and the given intrinsics.
TEST(Pcd, CloudWithoutColourIsGrey) {
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZ> cloud(8, 6);
  for (auto& p : cloud) p.x = 0.1f, p.y = -0.2f, p.z = 1.25f;
  cloud.at(3, 2).z = std::numeric_limits<float>::quiet_NaN();
  const std::string path = dir.str() + "/points.pcd";
  pcl::io::savePCDFileBinary(path, cloud);
  CameraModel given;
  given.fx = given.fy = 500.0;
  cv::Mat labels(1, 1, CV_16UC1, cv::Scalar(7));
  const RgbdFrame f = loadPcdFrame(path, {&given}, &labels);
  ASSERT_EQ(f.color.size(), cv::Size(8, 6));
  EXPECT_EQ(f.color.at<cv::Vec3b>(0, 0), cv::Vec3b(128, 128, 128));
  EXPECT_EQ(f.depth.at<uint16_t>(0, 0), 1250);
  EXPECT_EQ(f.depth.at<uint16_t>(2, 3), 0);  // the NaN point
  EXPECT_DOUBLE_EQ(f.camera.fx, 500.0);
  EXPECT_EQ(f.camera.width, 8);
  EXPECT_EQ(labels.at<uint16_t>(0, 0), 7);  // no label field: left as it was
}

TEST(Pcd, MosdCloudWithLabelsAndGivenIntrinsics) {
  RGBD_REQUIRE_SHARED_DATA(path, "mosd/test0.pcd");
  SourceOptions o;
  o.uri = "pcd:" + path;
  o.camera_given = true;
  o.camera.fx = o.camera.fy = 525.0;
  auto source = openSource(o);
  RgbdFrame f;
  ASSERT_TRUE(source->next(f));
  EXPECT_DOUBLE_EQ(f.camera.fx, 525.0);
  EXPECT_GT(cv::countNonZero(f.depth), 10000);  // the table and its objects (the rest is cropped to NaN)
}

TEST(Pcd, RgbPackedInAFloat) {
  RGBD_REQUIRE_SHARED_DATA(path, "pcl/office1.pcd");
  RgbdFrame f = loadPcdFrame(path);
  cv::Scalar mean = cv::mean(f.color);
  EXPECT_GT(mean[0] + mean[1] + mean[2], 30.0) << "colour lost";
  EXPECT_NEAR(f.camera.fx, 524.0, 8.0);
}

TEST(Sequence, TumFolderThroughSequenceFolder) {
  RGBD_REQUIRE_SHARED_DATA(color, "tum/TUM_color.png");
  RGBD_REQUIRE_SHARED_DATA(depth, "tum/TUM_depth.png");
  TempDir dir;
  const RgbdFrame frame = loadImagePair(color, depth, 5000.0, CameraModel{});
  {
    SequenceWriter w(dir.str() + "/seq", frame.camera);
    w.write(frame, 1305031102.175304);
    w.write(frame, 1305031102.211214);
  }
  SourceOptions o;
  o.uri = dir.str() + "/seq";  // bare folder with rgb.txt
  auto source = openSource(o);
  RgbdFrame f;
  ASSERT_TRUE(source->next(f));
  EXPECT_EQ(f.utime, 1305031102175304);
  EXPECT_EQ(cv::norm(f.depth, frame.depth, cv::NORM_INF), 0.0);
  ASSERT_TRUE(source->next(f));
  EXPECT_EQ(f.utime, 1305031102211214);
  EXPECT_EQ(f.seq, 1);
  EXPECT_FALSE(source->next(f));
}

TEST(Intrinsics, EstimateRecoversAKnownCamera) {
  CameraModel truth;
  truth.fx = 580.0;
  truth.fy = 570.0;
  truth.cx = 310.0;
  truth.cy = 250.0;
  cv::Mat xyz(480, 640, CV_32FC3, cv::Scalar(NAN, NAN, NAN));
  for (int v = 0; v < 480; v += 3)
    for (int u = 0; u < 640; u += 3) {
      const double z = 1.0 + 0.001 * u;
      const Eigen::Vector3f p = truth.backProject(u, v, z);
      xyz.at<cv::Vec3f>(v, u) = cv::Vec3f(p.x(), p.y(), p.z());
    }
  const CameraModel est = estimateIntrinsics(xyz);
  EXPECT_NEAR(est.fx, 580.0, 1e-2);
  EXPECT_NEAR(est.fy, 570.0, 1e-2);
  EXPECT_NEAR(est.cx, 310.0, 1e-2);
  EXPECT_NEAR(est.cy, 250.0, 1e-2);
}

// ---- bad input: one line naming the file and the reason ----------------------

TEST(BadInput, MissingFolder) {
  SourceOptions o;
  o.uri = "tum:/nonexistent/seq";
  const std::string e = errorOf([&] { openSource(o); });
  EXPECT_NE(e.find("/nonexistent/seq"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  o.uri = "/nonexistent/seq";
  EXPECT_NE(errorOf([&] { openSource(o); }).find("neither"), std::string::npos);
  o.uri = "pairs:/nonexistent";
  EXPECT_NE(errorOf([&] { openSource(o); }).find("no such folder"), std::string::npos);
}

TEST(BadInput, UnreadableImage) {
  TempDir dir;
  const std::string bogus = dir.str() + "/color.png", depth = dir.str() + "/depth.png";
  std::ofstream(bogus) << "not a png";
  cv::imwrite(depth, cv::Mat(4, 4, CV_16UC1, cv::Scalar(1000)));
  SourceOptions o;
  o.uri = "pair:" + bogus + "," + depth;
  auto source = openSource(o);
  RgbdFrame f;
  const std::string e = errorOf([&] { source->next(f); });
  EXPECT_NE(e.find("color.png"), std::string::npos) << e;
  EXPECT_NE(e.find("cannot be read"), std::string::npos) << e;
}

TEST(BadInput, DepthOfAnotherSize) {
  TempDir dir;
  const std::string color = dir.str() + "/c.png", depth = dir.str() + "/d.png";
  cv::imwrite(color, cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 20, 30)));
  cv::imwrite(depth, cv::Mat(24, 32, CV_16UC1, cv::Scalar(1000)));
  const std::string e = errorOf([&] { loadImagePair(color, depth, 1000.0, CameraModel{}); });
  EXPECT_NE(e.find("32x24 but colour image"), std::string::npos) << e;
  EXPECT_NE(e.find("64x48"), std::string::npos) << e;
  // An 8-bit "depth" image is refused too.
  cv::imwrite(depth, cv::Mat(48, 64, CV_8UC1, cv::Scalar(10)));
  EXPECT_NE(errorOf([&] { loadImagePair(color, depth, 1000.0, CameraModel{}); }).find("not 16-bit"), std::string::npos);
}

TEST(BadInput, TimestampListPointingAtMissingFiles) {
  RGBD_REQUIRE_SHARED_DATA(color, "tum/TUM_color.png");
  RGBD_REQUIRE_SHARED_DATA(depth, "tum/TUM_depth.png");
  TempDir dir;
  const RgbdFrame frame = loadImagePair(color, depth, 5000.0, CameraModel{});
  { SequenceWriter(dir.str() + "/seq", frame.camera).write(frame, 1.0); }
  std::ofstream(dir.str() + "/seq/rgb.txt", std::ios::app) << "2.000000 rgb/2.000000.png\n";
  std::ofstream(dir.str() + "/seq/depth.txt", std::ios::app) << "2.000000 depth/2.000000.png\n";
  SourceOptions o;
  o.uri = "tum:" + dir.str() + "/seq";
  const std::string e = errorOf([&] { openSource(o); });
  EXPECT_NE(e.find("2.000000.png"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST(BadInput, UnorganizedPcd) {
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZRGBA> cloud;
  cloud.resize(10);
  for (auto& p : cloud) p.x = p.y = p.z = 1.0f;
  const std::string path = dir.str() + "/flat.pcd";
  pcl::io::savePCDFileASCII(path, cloud);
  const std::string e = pcdErrorOf(path);
  EXPECT_NE(e.find("not organized"), std::string::npos) << e;
}

// "pcd:DIR" is the folder's .pcd files in name order; a folder without any, or a folder given
// to the loader itself (PCL's reader spins on it for ever), is a one-line error.
TEST(Pcd, FolderIsItsPcdFilesInNameOrder) {
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZRGBA> cloud(4, 3);
  for (auto& p : cloud) p.x = p.y = 0.1f, p.z = 1.0f;
  for (const char* name : {"b.pcd", "a.pcd", "c.pcd"}) {
    cloud.front().r = static_cast<uint8_t>(name[0]);  // which file a frame came from
    pcl::io::savePCDFileBinary(dir.str() + "/" + name, cloud);
  }
  std::ofstream(dir.str() + "/notes.txt") << "not a cloud\n";
  SourceOptions o;
  o.uri = "pcd:" + dir.str();
  o.camera_given = true;  // 12 points are too few to estimate them
  o.camera.fx = o.camera.fy = 525.0;
  auto source = openSource(o);
  std::string order;
  RgbdFrame f;
  while (source->next(f)) order += static_cast<char>(f.color.at<cv::Vec3b>(0, 0)[0]);
  EXPECT_EQ(order, "abc");

  TempDir empty;
  o.uri = "pcd:" + empty.str();
  std::string e = errorOf([&] { openSource(o); });
  EXPECT_NE(e.find("has no .pcd file"), std::string::npos) << e;
  e = pcdErrorOf(dir.str());
  EXPECT_NE(e.find("is not a file"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST(BadInput, UnknownScheme) {
  SourceOptions o;
  o.uri = "kinect2:0";
  const std::string e = errorOf([&] { openSource(o); });
  EXPECT_NE(e.find("unknown source scheme 'kinect2'"), std::string::npos) << e;
}

TEST(Freenect, AbsentKinectFailsCleanly) {
  if (freenectDeviceCount() > 0) GTEST_SKIP() << "a Kinect v1 is plugged in";
  SourceOptions o;
  o.uri = "freenect:";
  const std::string e = errorOf([&] { openSource(o); });
  EXPECT_NE(e.find("no Kinect v1 found"), std::string::npos) << e;
}

TEST(Registry, ASchemeCanBeAdded) {
  struct One : FrameSource {
    bool done = false;
    bool next(RgbdFrame& f) override {
      if (done) return false;
      f.color = cv::Mat(2, 2, CV_8UC3, cv::Scalar(1, 2, 3));
      f.depth = cv::Mat(2, 2, CV_16UC1, cv::Scalar(1000));
      done = true;
      return true;
    }
    std::string name() const override { return "one:"; }
  };
  registerSourceScheme("one", [](const std::string&, const SourceOptions&) { return std::make_unique<One>(); });
  SourceOptions o;
  o.uri = "one:whatever";
  auto s = openSource(o);
  RgbdFrame f;
  EXPECT_TRUE(s->next(f));
  EXPECT_FALSE(s->next(f));
}

TEST(Preloaded, ReplaysTheFramesFromMemoryWithTheClockGoingOn) {
  RGBD_REQUIRE_SHARED_DATA(color, "tum/TUM_color.png");
  RGBD_REQUIRE_SHARED_DATA(depth, "tum/TUM_depth.png");
  TempDir dir;
  const RgbdFrame frame = loadImagePair(color, depth, 5000.0, CameraModel{});
  RgbdFrame second = frame;
  second.depth = frame.depth.clone();
  second.depth.at<uint16_t>(0, 0) = 1234;  // tells the two frames apart
  {
    SequenceWriter w(dir.str() + "/seq", frame.camera);
    w.write(frame, 100.0);
    w.write(second, 100.1);
  }
  SourceOptions o;
  o.uri = "tum:" + dir.str() + "/seq";
  PreloadedSource source(openSource(o), 10, /*loop=*/true);
  ASSERT_EQ(source.size(), 2u);
  fs::remove_all(dir.str() + "/seq");  // from here on nothing is read from disk
  RgbdFrame f;
  std::vector<int64_t> utimes, seqs;
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(source.next(f));
    utimes.push_back(f.utime);
    seqs.push_back(f.seq);
    EXPECT_EQ(f.depth.at<uint16_t>(0, 0), i % 2 ? 1234 : frame.depth.at<uint16_t>(0, 0)) << i;
    EXPECT_EQ(cv::norm(f.color, frame.color, cv::NORM_INF), 0.0);
  }
  EXPECT_EQ(seqs, (std::vector<int64_t>{0, 1, 2, 3, 4}));
  // 100.0, 100.1, then one period (0.1 s) after the last: 100.2, 100.3, 100.4.
  EXPECT_EQ(utimes, (std::vector<int64_t>{100000000, 100100000, 100200000, 100300000, 100400000}));

  PreloadedSource once(std::make_unique<PreloadedSource>(std::move(source)), 1, /*loop=*/false);
  EXPECT_TRUE(once.next(f));
  EXPECT_FALSE(once.next(f));
}

TEST(Preloaded, RefusesALiveSourceAndAnEmptyOne) {
  struct Live : FrameSource {
    bool next(RgbdFrame&) override { return false; }
    std::string name() const override { return "live:"; }
    bool live() const override { return true; }
  };
  struct Empty : FrameSource {
    bool next(RgbdFrame&) override { return false; }
    std::string name() const override { return "empty:"; }
  };
  EXPECT_NE(errorOf([] { PreloadedSource(std::make_unique<Live>(), 5, true); }).find("live"), std::string::npos);
  EXPECT_NE(errorOf([] { PreloadedSource(std::make_unique<Empty>(), 5, true); }).find("no frame"), std::string::npos);
}
