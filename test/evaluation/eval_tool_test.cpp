// rgbd-eval end to end on a generated sequence (needs rgbd-synth and rgbd-eval
// in the build, i.e. the synth and segmenter modules; skips otherwise).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "test_images.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

std::string program(const std::string& name) { return rgbd::test::binDir() + "/" + name; }

TEST(RgbdEval, WritesTable1ForAGeneratedSequence) {
  if (!fs::exists(program("rgbd-eval")) || !fs::exists(program("rgbd-synth")))
    GTEST_SKIP() << "rgbd-eval or rgbd-synth not built (needs the segmenter and synth modules)";
  rgbd::test::TempDir dir;
  const std::string seq = dir.str() + "/seg09-floor", out = dir.str() + "/out", proto = dir.str() + "/proto.png";
  ASSERT_TRUE(cv::imwrite(proto, rgbd::detector_test::texturedImage({96, 128}, 3)));
  const auto synth = rgbd::test::runShell(program("rgbd-synth") + " --preset seg09-floor --frames 2 --out " + seq + " 2>&1");
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  const auto r = rgbd::test::runShell(program("rgbd-eval") + " --prototype " + proto + " --out " + out + " --draw " + seq + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(rgbd::test::readFile(out + "/table1.json"));
  ASSERT_EQ(j["sequences"], nlohmann::json::array({"seg09-floor"}));
  for (const char* m : {"image-only", "multi-scale", "single-scale", "target-scaling"}) {
    ASSERT_TRUE(j["methods"].contains(m)) << j.dump();
    const double f = j["methods"][m]["seg09-floor"].get<double>();
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 1.0);
    EXPECT_TRUE(j["ap"].contains(m));
  }
  EXPECT_EQ(j["frames"]["seg09-floor"]["labelled"].get<int>(), 2);
  EXPECT_NE(rgbd::test::readFile(out + "/table1.md").find("| target-scaling |"), std::string::npos);
  EXPECT_EQ(std::distance(fs::directory_iterator(out + "/seg09-floor"), fs::directory_iterator{}), 2);
}

TEST(RgbdEval, BadInputGivesOneLineErrors) {
  if (!fs::exists(program("rgbd-eval"))) GTEST_SKIP() << "rgbd-eval not built (needs the segmenter module)";
  rgbd::test::TempDir dir;
  const auto no_proto = rgbd::test::runShell("RGBD_DEFAULT_PROTOTYPE=/nonexistent.png " + program("rgbd-eval") +
                                             " --out " + dir.str() + " " + dir.str() + " 2>&1");
  EXPECT_NE(no_proto.exit_code, 0);
  EXPECT_NE(no_proto.output.find("--prototype"), std::string::npos) << no_proto.output;
  const auto not_a_seq = rgbd::test::runShell(program("rgbd-eval") + " --prototype " + dir.str() + "/none.png --out " +
                                              dir.str() + "/o " + dir.str() + " 2>&1");
  EXPECT_NE(not_a_seq.exit_code, 0);
  EXPECT_NE(not_a_seq.output.find("none.png"), std::string::npos) << not_a_seq.output;
  cv::imwrite(dir.str() + "/p.png", rgbd::detector_test::texturedImage({64, 64}, 1));
  const auto bad_seq = rgbd::test::runShell(program("rgbd-eval") + " --prototype " + dir.str() + "/p.png --out " +
                                            dir.str() + "/o " + dir.str() + " 2>&1");
  EXPECT_NE(bad_seq.exit_code, 0);
  EXPECT_NE(bad_seq.output.find("rgbd-eval: "), std::string::npos) << bad_seq.output;
  const auto help = rgbd::test::runShell(program("rgbd-eval") + " --help");
  EXPECT_EQ(help.exit_code, 0);
}

}  // namespace
