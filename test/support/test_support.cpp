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

std::string sharedModelsDir() {
  std::string dir = RGBD_SHARED_MODELS_DIR;
  if (const char* env = std::getenv("RGBD_SHARED_MODELS"); env && *env) dir = env;
  return dir;
}

std::string sharedModelFile(const std::string& relative) {
  const std::filesystem::path p = std::filesystem::path(sharedModelsDir()) / relative;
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

namespace rgbd::test {

std::pair<CommandResult, CommandResult> runOnTwoHosts(const std::string& script_a, const std::string& script_b) {
  TempDir dir;
  const std::string tag = std::to_string(getpid() % 100000);
  const std::string a = "rgbd-a-" + tag, b = "rgbd-b-" + tag, va = "va" + tag, vb = "vb" + tag;
  const std::string subnet = "10.231." + std::to_string(getpid() % 250);
  std::ostringstream setup;
  setup << "set -e\n"
        << "ip netns add " << a << "\nip netns add " << b << "\n"
        << "ip link add " << va << " type veth peer name " << vb << "\n"
        << "ip link set " << va << " netns " << a << "\nip link set " << vb << " netns " << b << "\n"
        << "ip -n " << a << " addr add " << subnet << ".1/24 dev " << va << "\n"
        << "ip -n " << b << " addr add " << subnet << ".2/24 dev " << vb << "\n"
        << "ip -n " << a << " link set lo up\nip -n " << b << " link set lo up\n"
        << "ip -n " << a << " link set " << va << " up multicast on\n"
        << "ip -n " << b << " link set " << vb << " up multicast on\n"
        << "ip -n " << a << " route add 224.0.0.0/4 dev " << va << "\n"
        << "ip -n " << b << " route add 224.0.0.0/4 dev " << vb << "\n";
  const CommandResult made = runShell(setup.str());
  if (made.exit_code != 0) {
    runShell("ip netns del " + a + "; ip netns del " + b);
    return {made, made};
  }
  const std::string d = dir.str();
  std::ofstream(d + "/a.sh") << script_a << "\n";
  std::ofstream(d + "/b.sh") << script_b << "\n";
  std::ostringstream run;
  run << "ip netns exec " << b << " sh " << d << "/b.sh > " << d << "/b.out 2>&1 &\nB=$!\n"
      << "ip netns exec " << a << " sh " << d << "/a.sh > " << d << "/a.out 2>&1\necho $? > " << d << "/a.rc\n"
      << "wait $B\necho $? > " << d << "/b.rc\n";
  runShell(run.str());
  CommandResult ra{std::atoi(readFile(d + "/a.rc").c_str()), readFile(d + "/a.out")};
  CommandResult rb{std::atoi(readFile(d + "/b.rc").c_str()), readFile(d + "/b.out")};
  runShell("ip netns del " + a + "; ip netns del " + b);
  return {ra, rb};
}

}  // namespace rgbd::test
