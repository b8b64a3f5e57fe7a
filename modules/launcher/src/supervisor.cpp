#include "rgbd/launcher/supervisor.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

namespace fs = std::filesystem;

namespace rgbd::launcher {
namespace {

int64_t steadyMicros() {
  using namespace std::chrono;
  return duration_cast<microseconds>(steady_clock::now().time_since_epoch()).count();
}

std::string describeExit(int status) {
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" +
                                  strsignal(WTERMSIG(status)) + ")";
  return "stopped";
}

// "0.2", "1.6", "10": seconds as a person writes them.
std::string formatSeconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", s);
  return buf;
}

}  // namespace

Supervisor::Supervisor(PipelineConfig config, std::string config_dir, std::string bin_dir, std::vector<std::string> env)
    : config_(std::move(config)), config_dir_(std::move(config_dir)), bin_dir_(std::move(bin_dir)), env_(std::move(env)) {}

Supervisor::~Supervisor() { stopAll(); }

std::string Supervisor::resolveProgram(const std::string& name) const {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const fs::path local = fs::path(bin_dir_) / name;
  if (access(local.c_str(), X_OK) == 0) return local.string();
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = dirs.find(':', start);
    const fs::path candidate = fs::path(dirs.substr(start, end - start)) / name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return "";
}

void Supervisor::startAll() {
  std::error_code ec;
  fs::create_directories(config_.log_dir, ec);
  if (!fs::is_directory(config_.log_dir)) throw std::runtime_error("cannot create log folder " + config_.log_dir);
  for (const ModuleSpec& spec : config_.modules) {
    ProcessState p;
    p.spec = spec;
    p.argv = expandCommand(spec.command, config_, config_dir_, bin_dir_);
    const std::string program = resolveProgram(p.argv[0]);
    if (program.empty()) {
      if (spec.required)
        throw std::runtime_error("module " + spec.name + ": program '" + p.argv[0] + "' not found in " + bin_dir_ +
                                 " or PATH (build the project first)");
      continue;
    }
    p.argv[0] = program;
    p.log_file = (fs::path(config_.log_dir) / (spec.name + ".log")).string();
    processes_.push_back(p);
  }
  for (ProcessState& p : processes_) {
    start(p);
    // In order: let each module subscribe before its producer starts.
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}

void Supervisor::start(ProcessState& p) {
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed for " + p.spec.name);
  if (pid == 0) {
    setpgid(0, 0);  // its own process group: a terminal's Ctrl-C goes to the launcher, which stops it in order
    const int fd = open(p.log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    const int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, STDIN_FILENO);
    for (const std::string& kv : env_) putenv(strdup(kv.c_str()));
    std::vector<char*> argv;
    for (const std::string& a : p.argv) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  p.pid = pid;
  p.started_utime = steadyMicros();
  p.restart_at_utime = 0;
}

std::vector<std::string> Supervisor::poll(int64_t) {
  std::vector<std::string> events;
  const int64_t now = steadyMicros();
  for (ProcessState& p : processes_) {
    if (p.pid > 0) {
      int status = 0;
      const pid_t r = waitpid(p.pid, &status, WNOHANG);
      if (r == p.pid) {
        p.last_exit = describeExit(status);
        p.pid = -1;
        const double uptime_s = (now - p.started_utime) / 1e6;
        p.quick_exits = uptime_s < config_.quick_exit_s ? p.quick_exits + 1 : 0;
        if (p.spec.restart && config_.start_limit > 0 && p.quick_exits >= config_.start_limit) {
          p.given_up = true;
          events.push_back(p.spec.name + " " + p.last_exit + " within " + formatSeconds(config_.quick_exit_s) +
                           " s of its start, " + std::to_string(p.quick_exits) + " times in a row; not restarted (log: " +
                           p.log_file + ")");
        } else if (p.spec.restart) {
          // Doubling waits for a module that fails at start (a missing model, a busy device):
          // it is retried, but does not flood its log or the CPU.
          const double delay_s = std::min(config_.restart_delay_max_s,
                                          config_.restart_delay_s * std::pow(2.0, std::max(0, p.quick_exits - 1)));
          p.restart_at_utime = now + static_cast<int64_t>(delay_s * 1e6);
          events.push_back(p.spec.name + " " + p.last_exit + "; restarting in " + formatSeconds(delay_s) +
                           " s (log: " + p.log_file + ")");
        } else {
          events.push_back(p.spec.name + " " + p.last_exit + "; not restarted (log: " + p.log_file + ")");
        }
      }
    } else if (p.restart_at_utime > 0 && now >= p.restart_at_utime) {
      start(p);
      ++p.restarts;
      events.push_back(p.spec.name + " restarted (pid " + std::to_string(p.pid) + ", restart " +
                       std::to_string(p.restarts) + ")");
    }
  }
  return events;
}

const ProcessState* Supervisor::givenUpRequired() const {
  for (const ProcessState& p : processes_)
    if (p.given_up && p.spec.required) return &p;
  return nullptr;
}

void Supervisor::stopAll() {
  for (auto it = processes_.rbegin(); it != processes_.rend(); ++it)
    if (it->pid > 0) kill(it->pid, SIGTERM);
  const int64_t deadline = steadyMicros() + static_cast<int64_t>(config_.stop_timeout_s * 1e6);
  for (ProcessState& p : processes_) {
    while (p.pid > 0) {
      int status = 0;
      const pid_t r = waitpid(p.pid, &status, WNOHANG);
      if (r == p.pid || r < 0) {
        p.last_exit = r == p.pid ? describeExit(status) : "gone";
        p.pid = -1;
        break;
      }
      if (steadyMicros() > deadline) {
        kill(p.pid, SIGKILL);
        waitpid(p.pid, &status, 0);
        p.last_exit = "killed after " + std::to_string(config_.stop_timeout_s) + " s";
        p.pid = -1;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    p.restart_at_utime = 0;
  }
}

}  // namespace rgbd::launcher
