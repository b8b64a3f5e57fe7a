#pragma once
// Shared helpers for the tests: the real data folder, the build's programs,
// temporary folders, and processes run inside a private network namespace.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace rgbd::test {

/// ../shared/data (or $RGBD_SHARED_DATA); "" when absent.
std::string sharedDataDir();
/// The path of a file under the shared data folder; "" when it or the folder is absent.
std::string sharedDataFile(const std::string& relative);
/// ../shared/models (or $RGBD_SHARED_MODELS), the pretrained networks.
std::string sharedModelsDir();
/// The path of a file under sharedModelsDir(); "" when it or the folder is absent.
std::string sharedModelFile(const std::string& relative);
/// build/bin, where every program of the project lands.
std::string binDir();
std::string sourceDir();
/// The jar of the project's LCM types ("" when no JDK was found at build time).
std::string lcmTypesJar();

/// Why a private network namespace cannot be made here ("" when it can): needs root and unshare.
std::string netnsUnavailableReason();

struct CommandResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr together
};

/// Runs `script` with /bin/sh and returns its exit code and output.
CommandResult runShell(const std::string& script);

/// Runs `script` inside a fresh network namespace whose only interface is
/// loopback, with multicast routed to it: udpm traffic never leaves the machine.
CommandResult runInPrivateNetwork(const std::string& script);

/// Two "hosts" on one machine: network namespaces joined by a veth pair
/// (10.231.<n>.1 and .2, multicast routed over the link), for multi-machine tests.
/// Runs `script_a` in the first and `script_b` in the second concurrently and
/// returns both results; the namespaces are deleted afterwards. LCM URLs there
/// need ttl=1 to cross the link.
std::pair<CommandResult, CommandResult> runOnTwoHosts(const std::string& script_a, const std::string& script_b);

/// A temporary folder removed at the end of the scope.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::string str() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

std::string readFile(const std::string& path);

/// A parameterised test's name from a program or preset name: "seg10-desk" -> "seg10_desk"
/// (gtest names allow no '-'). Use as INSTANTIATE_TEST_SUITE_P's name generator.
struct DashlessName {
  template <class ParamInfo>
  std::string operator()(const ParamInfo& info) const {
    std::string n = info.param;
    for (char& c : n)
      if (c == '-') c = '_';
    return n;
  }
};

}  // namespace rgbd::test

/// Skips the test, saying why, when the shared data file is absent.
#define RGBD_REQUIRE_SHARED_DATA(var, relative)                                                    \
  const std::string var = ::rgbd::test::sharedDataFile(relative);                               \
  if (var.empty()) GTEST_SKIP() << "shared data '" << (relative) << "' is absent (looked in "       \
                                << ::rgbd::test::sharedDataDir() << "; set RGBD_SHARED_DATA)"

/// Skips the test, saying why, when the shared pretrained network file is absent.
#define RGBD_REQUIRE_SHARED_MODEL(var, relative)                                                 \
  const std::string var = ::rgbd::test::sharedModelFile(relative);                            \
  if (var.empty()) GTEST_SKIP() << "shared model '" << (relative) << "' is absent (looked in "    \
                                << ::rgbd::test::sharedModelsDir() << "; set RGBD_SHARED_MODELS)"

/// Skips the test, saying why, when no private network namespace can be made.
#define RGBD_REQUIRE_NETNS()                                                      \
  do {                                                                            \
    const std::string why_ = ::rgbd::test::netnsUnavailableReason();          \
    if (!why_.empty()) GTEST_SKIP() << "needs a private network namespace: " << why_; \
  } while (0)
