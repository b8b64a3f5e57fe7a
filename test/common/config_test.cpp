#include <gtest/gtest.h>

#include <fstream>

#include "rgbd/config.hpp"
#include "test_support.hpp"

using namespace rgbd;

namespace {

struct Params {
  double leaf = 0.01;
  int order = 2;
  std::string mode = "fast";
  std::vector<double> scales{1.0};
  bool flag = false;
};

void addParams(CLI::App& app, Params& p) {
  app.add_option("--voxel-leaf-size", p.leaf, "metres")->check(CLI::PositiveNumber);
  app.add_option("--mls-order", p.order);
  app.add_option("--mode", p.mode)->check(CLI::IsMember({"fast", "paper"}));
  app.add_option("--scales", p.scales);
  app.add_flag("--use-flag", p.flag);
}

int parse(CLI::App& app, std::vector<std::string> args) {
  std::vector<char*> argv;
  static std::string prog = "test";
  argv.push_back(prog.data());
  for (auto& a : args) argv.push_back(a.data());
  return parseCommandLine(app, static_cast<int>(argv.size()), argv.data());
}

}  // namespace

TEST(Config, YamlSetsOptionsAndCommandLineWins) {
  test::TempDir dir;
  const std::string file = dir.str() + "/m.yaml";
  std::ofstream(file) << "voxel_leaf_size: 0.02   # metres\nmls:\n  order: 3\nmode: paper\nscales: [0.4, 0.5]\nuse_flag: true\n";
  CLI::App app{"test"};
  Params p;
  addParams(app, p);
  enableYamlConfig(app, "no-such-module");
  EXPECT_EQ(parse(app, {"--config", file, "--mode", "fast"}), -1);
  EXPECT_DOUBLE_EQ(p.leaf, 0.02);
  EXPECT_EQ(p.order, 3);
  EXPECT_EQ(p.mode, "fast");  // the flag overrides the file
  EXPECT_EQ(p.scales, (std::vector<double>{0.4, 0.5}));
  EXPECT_TRUE(p.flag);
}

TEST(Config, UnknownKeyBadValueAndMissingFileAreErrors) {
  test::TempDir dir;
  const std::string unknown = dir.str() + "/unknown.yaml", bad = dir.str() + "/bad.yaml", broken = dir.str() + "/broken.yaml";
  std::ofstream(unknown) << "voxel_leaf_sise: 0.02\n";
  std::ofstream(bad) << "voxel_leaf_size: -1\n";
  std::ofstream(broken) << "mode: [unclosed\n";
  const std::string odd_key = dir.str() + "/odd.yaml";  // "? \n:" is a null key: found by fuzz_config
  std::ofstream(odd_key) << "?\n:\n";
  for (const std::string& f : {unknown, bad, broken, odd_key, dir.str() + "/absent.yaml"}) {
    CLI::App app{"test"};
    Params p;
    addParams(app, p);
    enableYamlConfig(app, "no-such-module");
    EXPECT_GT(parse(app, {"--config", f}), 0) << f;
  }
}

TEST(Config, PrintConfigWritesYamlThatReadsBack) {
  test::TempDir dir;
  CLI::App app{"test"};
  Params p;
  addParams(app, p);
  enableYamlConfig(app, "no-such-module");
  test::CommandResult out;
  std::stringstream captured;
  auto* old = std::cout.rdbuf(captured.rdbuf());
  const int rc = parse(app, {"--voxel-leaf-size", "0.05", "--print-config"});
  std::cout.rdbuf(old);
  EXPECT_EQ(rc, 0);
  EXPECT_NE(captured.str().find("voxel_leaf_size: 0.05"), std::string::npos) << captured.str();
  const std::string file = dir.str() + "/printed.yaml";
  std::ofstream(file) << captured.str();
  CLI::App again{"test"};
  Params q;
  addParams(again, q);
  enableYamlConfig(again, "no-such-module");
  EXPECT_EQ(parse(again, {"--config", file}), -1);
  EXPECT_DOUBLE_EQ(q.leaf, 0.05);
}

TEST(Config, BuildTreeProgramsReadTheSourceConfigInstalledOnesEtcRgbd) {
  const std::string source_config = test::sourceDir() + "/config";
  // A program of the build (build/bin, as every test is) reads the source tree's files...
  EXPECT_EQ(std::filesystem::weakly_canonical(configDirForProgram(test::binDir() + "/hog-detector")),
            std::filesystem::weakly_canonical(source_config));
  // ...one anywhere else is an installed copy: the package's conffiles.
  EXPECT_EQ(configDirForProgram("/usr/bin/hog-detector"), "/etc/rgbd");
  EXPECT_EQ(configDirForProgram("/tmp/root/usr/local/bin/segmenter"), "/etc/rgbd");
  // This test runs from build/bin, so with no RGBD_CONFIG_DIR it finds the source tree's files.
  if (const char* env = std::getenv("RGBD_CONFIG_DIR"); env && *env) GTEST_SKIP() << "RGBD_CONFIG_DIR is set";
  EXPECT_EQ(std::filesystem::weakly_canonical(configDir()), std::filesystem::weakly_canonical(source_config));
  EXPECT_TRUE(std::filesystem::exists(configDir() + "/hog-detector.yaml"));
}

// A data file the build made is found where the build wrote it; an installed program looks under
// its own ../share/rgbd; a file neither has is named as the build path (the error names it).
TEST(Config, DataFilePathPrefersTheBuildFileThenTheProgramsShare) {
  rgbd::test::TempDir dir;
  const std::string made = dir.str() + "/whitened_hog_model.json";
  std::ofstream(made) << "{}";
  EXPECT_EQ(rgbd::dataFilePath(made), made);
  const std::string missing = dir.str() + "/no-such-data-file-7f3a.json";
  EXPECT_EQ(rgbd::dataFilePath(missing), missing);
}
