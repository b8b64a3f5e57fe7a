#include "test_support.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

namespace rgbd::test {

std::string sharedDataDir() {
  std::string dir = RGBD_SHARED_DATA_DIR;
  if (const char* env = std::getenv("RGBD_SHARED_DATA"); env && *env) dir = env;
  return std::filesystem::is_directory(dir) ? std::filesystem::canonical(dir).string() : dir;
}

std::string sharedDataFile(const std::string& relative) {
  const std::filesystem::path p = std::filesystem::path(sharedDataDir()) / relative;
  return std::filesystem::exists(p) ? p.string() : "";
}

std::string binDir() { return RGBD_BIN_DIR; }
std::string sourceDir() { return RGBD_SOURCE_DIR; }
std::string lcmTypesJar() { return RGBD_LCMTYPES_JAR; }

CommandResult runShell(const std::string& script) {
  CommandResult result;
  const std::string command = "( " + script + " ) 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) result.output.append(buf.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

std::string netnsUnavailableReason() {
  if (geteuid() != 0) return "not root";
  const CommandResult r = runShell("command -v unshare >/dev/null && command -v ip >/dev/null && unshare -n true");
  if (r.exit_code != 0) return "unshare -n failed: " + r.output;
  return "";
}

CommandResult runInPrivateNetwork(const std::string& script) {
  TempDir dir;
  const std::string file = dir.str() + "/script.sh";
  std::ofstream(file) << "set -e\nip link set lo up\nip link set lo multicast on\n"
                         "ip route add 224.0.0.0/4 dev lo\nset +e\n"
                      << script << "\n";
  return runShell("unshare -n sh " + file);
}

TempDir::TempDir() {
  std::random_device rd;
  path_ = std::filesystem::temp_directory_path() / ("rgbd-test-" + std::to_string(getpid()) + "-" + std::to_string(rd()));
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace rgbd::test
