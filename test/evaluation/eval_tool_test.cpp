// rgbd-eval end to end on small hand-labelled sequences (needs rgbd-eval in the
// build, i.e. the segmenter module; skips otherwise) and its bad-input errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <tuple>

#include "rgbd/sequence_folder.hpp"
#include "test_images.hpp"
#include "test_messages.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

std::string program(const std::string& name) { return rgbd::test::binDir() + "/" + name; }

// A small sequence of textured frames with hand-made labels, written with SequenceWriter.
void writeSequence(const std::string& path, const std::vector<std::vector<cv::Rect>>& labels, double t0) {
  rgbd::SequenceWriter w(path, rgbd::test::makeRgbdFrame(320, 240).camera);
  for (size_t i = 0; i < labels.size(); ++i) {
    rgbd::RgbdFrame f = rgbd::test::makeRgbdFrame(320, 240, static_cast<int64_t>(i));
    f.color = rgbd::detector_test::texturedImage({320, 240}, 10 + static_cast<unsigned>(i));
    std::vector<rgbd::BoxLabel> boxes;
    for (const cv::Rect& r : labels[i]) boxes.push_back({r, "backpack"});
    w.write(f, t0 + static_cast<double>(i), boxes);
  }
}

std::vector<std::vector<std::string>> csvRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    rows.emplace_back();
    std::istringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) rows.back().push_back(f);
    if (!line.empty() && line.back() == ',') rows.back().push_back("");
  }
  return rows;
}

// Every frame's outcome is known whatever the detector sees: image-only slides its
// prototype over the whole frame, so it always reports a best window, and that window's
// centre is inside a label covering the frame and never inside a 1-pixel label at (0, 0);
// whitened-hog with threshold 1 reports nothing (its probabilities are < 1).
TEST(RgbdEval, KnownOutcomesOnHandLabelledFrames) {
  if (!fs::exists(program("rgbd-eval"))) GTEST_SKIP() << "rgbd-eval not built (needs the segmenter module)";
  rgbd::test::TempDir dir;
  const cv::Rect all(0, 0, 320, 240), corner(0, 0, 1, 1);
  writeSequence(dir.str() + "/mixed", {{all}, {corner}, {}, {}}, 100.0);  // found, wrong place, 2 negatives
  writeSequence(dir.str() + "/bag-only", {{all}}, 200.0);                 // no frame without a label
  writeSequence(dir.str() + "/unlabelled", {{}, {}}, 300.0);
  fs::remove(dir.path() / "unlabelled" / "labels.csv");                   // its frames cannot be scored
  const std::string out = dir.str() + "/out", proto = dir.str() + "/proto.png";
  ASSERT_TRUE(cv::imwrite(proto, rgbd::detector_test::texturedImage({96, 128}, 3)));
  const auto r = rgbd::test::runShell(program("rgbd-eval") + " --prototype " + proto +
                                      " --methods image-only,whitened-hog --whitened-threshold 1 --draw --out " + out +
                                      " " + dir.str() + "/mixed " + dir.str() + "/bag-only " + dir.str() +
                                      "/unlabelled 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;

  const nlohmann::json j = nlohmann::json::parse(rgbd::test::readFile(out + "/table1.json"));
  ASSERT_EQ(j["sequences"], nlohmann::json::array({"mixed", "bag-only", "unlabelled"}));
  EXPECT_DOUBLE_EQ(j["methods"]["image-only"]["mixed"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["methods"]["image-only"]["bag-only"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["methods"]["whitened-hog"]["mixed"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["mean"]["image-only"].get<double>(), 0.75);
  EXPECT_EQ(j["frames"]["mixed"], (nlohmann::json{{"total", 4}, {"labelled", 2}}));
  EXPECT_EQ(j["frames"]["unlabelled"], (nlohmann::json{{"total", 2}, {"labelled", 0}}));
  const nlohmann::json& io = j["outcomes"]["image-only"];
  EXPECT_EQ(io["found"], 2);
  EXPECT_EQ(io["false_positive"], 3);
  EXPECT_EQ(io["missed"], 0);
  EXPECT_EQ(io["correct_rejection"], 0);
  EXPECT_EQ(io["negative_frames"], 2);
  EXPECT_EQ(io["negative_false_positives"], 2);
  EXPECT_DOUBLE_EQ(io["false_positives_per_negative_frame"].get<double>(), 1.0);
  EXPECT_TRUE(io["sequences"]["bag-only"]["false_positives_per_negative_frame"].is_null());
  const nlohmann::json& wh = j["outcomes"]["whitened-hog"];
  EXPECT_EQ(wh["missed"], 3);
  EXPECT_EQ(wh["correct_rejection"], 2);
  EXPECT_EQ(wh["negative_false_positives"], 0);
  EXPECT_DOUBLE_EQ(wh["false_positives_per_negative_frame"].get<double>(), 0.0);

  // frames.csv: a row per scored frame and method, in frame order; none for the unlabelled sequence.
  const auto rows = csvRows(rgbd::test::readFile(out + "/frames.csv"));
  ASSERT_EQ(rows.size(), 1u + 5 * 2);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"sequence", "timestamp", "method", "x", "y", "w", "h", "score", "outcome"}));
  const std::vector<std::tuple<std::string, std::string, std::string, std::string>> want{
      {"mixed", "100.000000", "image-only", "found"},        {"mixed", "100.000000", "whitened-hog", "missed"},
      {"mixed", "101.000000", "image-only", "false_positive"}, {"mixed", "101.000000", "whitened-hog", "missed"},
      {"mixed", "102.000000", "image-only", "false_positive"}, {"mixed", "102.000000", "whitened-hog", "correct_rejection"},
      {"mixed", "103.000000", "image-only", "false_positive"}, {"mixed", "103.000000", "whitened-hog", "correct_rejection"},
      {"bag-only", "200.000000", "image-only", "found"},     {"bag-only", "200.000000", "whitened-hog", "missed"}};
  for (size_t k = 0; k < want.size(); ++k) {
    const auto& row = rows[k + 1];
    ASSERT_EQ(row.size(), 9u) << k;
    EXPECT_EQ(std::make_tuple(row[0], row[1], row[2], row[8]), want[k]) << k;
    const bool detected = row[2] == "image-only";
    for (size_t c = 3; c < 8; ++c) EXPECT_EQ(row[c].empty(), !detected) << k << " column " << c;
    if (detected) {  // a box inside the 320x240 frame
      const cv::Rect box(std::stoi(row[3]), std::stoi(row[4]), std::stoi(row[5]), std::stoi(row[6]));
      EXPECT_EQ(box & all, box) << k;
      EXPECT_GT(box.area(), 1) << k;
    }
  }
  const std::string md = rgbd::test::readFile(out + "/table1.md");
  EXPECT_NE(md.find("| image-only | 0.50 | 1.00 | - | 0.75 |"), std::string::npos) << md;  // Table 1
  EXPECT_NE(md.find("| image-only | 1.00 | - | - | 1.00 |"), std::string::npos) << md;     // false positives
  EXPECT_NE(md.find("| whitened-hog | 0 | 0 | 3 | 2 | 2 | 0 | 0.00 |"), std::string::npos) << md;
  EXPECT_NE(rgbd::test::readFile(out + "/report.html").find("False positives per frame without a label"),
            std::string::npos);
  EXPECT_EQ(std::distance(fs::directory_iterator(out + "/mixed"), fs::directory_iterator{}), 4);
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
