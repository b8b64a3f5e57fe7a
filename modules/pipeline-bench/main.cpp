// rgbd-bench: runs the pipeline (config/bench.yaml) on a source at the
// sensor's 30 Hz and flat out, in fast and paper mode, and measures per stage
// and end to end (capture time -> detections): throughput, latency
// p50/p95/p99, dropped frames, CPU and memory of every process.
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <map>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "rgbd/config.hpp"
#include "rgbd/launcher/private_network.hpp"
#include "rgbd/launcher/supervisor.hpp"
#include "rgbd/lcm_node.hpp"
#include "rgbd/pipeline_bench/pipeline_bench.hpp"
#ifdef RGBD_BENCH_IN_PROCESS
#include "rgbd/pipeline_bench/in_process.hpp"
#endif

namespace fs = std::filesystem;
using namespace rgbd;

namespace {

struct Recorder {
  bench::StageTimes* times = nullptr;
  int64_t count_from = 0, count_to = 0;
  std::map<std::string, int64_t> published;  // messages per channel received in [count_from, count_to)
  void handle(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    int64_t utime, seq;
    const int64_t now = nowMicros();
    if (bench::peekStamp(rbuf->data, rbuf->data_size, utime, seq)) times->add(channel, seq, utime, now);
    if (now >= count_from && now < count_to) ++published[channel];
  }
};

// The channel each module of bench.yaml publishes: its CPU is divided by these messages.
const std::map<std::string, std::string> kOutputChannel = {{"kinect-capture", kFrameChannel},
                                                           {"cloud-filter", kCloudChannel},
                                                           {"segmenter", kSegmentsChannel},
                                                           {"dnn-detector", "RGBD_EVIDENCE"},
                                                           {"hog-detector", kDetectionsChannel}};

// A generated TUM sequence folder (made once): replayed from memory by
// kinect-capture --preload, so the source costs neither rendering nor decoding.
std::string generatedSequence(const std::string& out_dir, const std::string& bin_dir) {
  const std::string dir = out_dir + "/sequence-seg09-floor";
  if (fs::exists(dir + "/rgb.txt")) return dir;
  std::string synth = bin_dir + "/rgbd-synth";
  if (!fs::exists(synth)) synth = "rgbd-synth";
  const std::string cmd = synth + " --preset seg09-floor --frames 60 --out '" + dir + "' > '" + out_dir + "/synth.log' 2>&1";
  std::cout << "rgbd-bench: generating " << dir << " (rgbd-synth, once) ..." << std::endl;
  if (std::system(cmd.c_str()) != 0 || !fs::exists(dir + "/rgb.txt"))
    throw std::runtime_error("cannot generate the source sequence (" + cmd + "); pass --source");
  return dir;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string selfBinDir() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? "." : self.parent_path().string();
}

/// Each process's in-process cost beside its CPU per message (in_process.hpp), when built with the stages.
nlohmann::json inProcessFigures(const std::string& source, const std::string& mode, int frames,
                                const std::string& config_dir) {
  nlohmann::json out = nlohmann::json::object();
#ifdef RGBD_BENCH_IN_PROCESS
  if (frames <= 0) return out;
  std::cout << "rgbd-bench: " << mode << ", the stages in process on " << frames << " frames ..." << std::flush;
  for (const auto& [name, c] : bench::inProcessCosts(source, mode == "paper", frames, config_dir))
    out[name] = {{"algorithm_ms", std::round(c.algorithm_ms * 100) / 100},
                 {"with_messages_ms", std::round(c.with_messages_ms * 100) / 100}, {"frames", c.frames}};
  std::cout << " done" << std::endl;
#else
  (void)source, (void)mode, (void)frames, (void)config_dir;
#endif
  return out;
}

struct BenchOptions {
  std::string pipeline_file = configDir() + "/bench.yaml", source, modes = "fast,paper", rates = "30,0",
              out_dir = "out/bench", lcm_url;
  double duration = 20, warmup = 3, tail = 6;
  int in_process_frames = 60;
  int in_flight = 2;  ///< flat out: frames published but not yet detected
  bool private_network = true;
  // For experiments with the heap: every node already keeps freed memory itself
  // (rgbd::keepFreedMemory in LcmNode), so the default gives nothing.
  std::string tunables;
  std::string configFolder() const { return fs::path(pipeline_file).parent_path().string(); }
};

void addOptions(CLI::App& app, BenchOptions& o) {
  app.add_option("--pipeline", o.pipeline_file,
                 "Pipeline to measure ({mode}, {rate}, {source}, {pace_by}, {in_flight} are filled in)")
      ->capture_default_str();
  app.add_option("--source", o.source,
                 "Frame source for kinect-capture (tum:DIR, a sequence folder, synthetic:PRESET, ...); default: a "
                 "60-frame seg09-floor sequence generated once into --out, replayed from memory");
  app.add_option("--modes", o.modes, "Comma-separated: fast, paper")->capture_default_str();
  app.add_option("--rates", o.rates, "Comma-separated capture rates in Hz; 0 = flat out")->capture_default_str();
  app.add_option("--duration", o.duration, "Seconds measured per run (after the warm-up)")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--warmup", o.warmup, "Seconds ignored at the start of each run")->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--tail", o.tail,
                 "Seconds waited after the window for its last frames' detections (paper mode takes ~4 s)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--out", o.out_dir, "Folder of bench.json, bench.md and the modules' logs")->capture_default_str();
  app.add_option("--lcm-url", o.lcm_url, "LCM URL (default: the project's, in a private network namespace)");
  app.add_flag("!--host-network", o.private_network, "Do not enter a private network namespace");
  app.add_option("--in-process-frames", o.in_process_frames,
                 "Frames on which each stage also runs inside the bench's own process, for its cost without being a "
                 "process (0 = not measured)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--in-flight", o.in_flight,
                 "Flat out: frames published but not yet detected. 2: a frame's end-to-end latency stays that of "
                 "a lone frame, and the rate is bound at 2 / latency; 3: every stage works at once and the cores "
                 "fill, and a node that gets frames faster than it takes them keeps the newest (drops)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  app.add_option("--glibc-tunables", o.tunables, "GLIBC_TUNABLES given to every module (\"\" = none)")
      ->capture_default_str();
}

/// One process's CPU and memory over a run: its first and last sample and the largest RSS.
struct ProcessTrack {
  bench::ProcessSample first, last;
  int64_t first_t = 0, last_t = 0;  ///< when they were taken (microseconds)
  double rss_max = 0;
  void add(const bench::ProcessSample& s, int64_t now) {
    if (!first_t) {
      first = s;
      first_t = now;
    }
    last = s;
    last_t = now;
    rss_max = std::max(rss_max, s.rss_mb);
  }
};

nlohmann::json round1(double x) { return std::isfinite(x) ? nlohmann::json(std::round(x * 10) / 10) : nlohmann::json(nullptr); }

/// Per process: CPU percent, largest RSS, CPU per published message and the in-process cost.
nlohmann::json processFigures(const std::map<std::string, ProcessTrack>& tracks, const Recorder& recorder,
                              double duration, const nlohmann::json& in_process) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, t] : tracks) {
    // CPU over the time between this process's first and last sample (a restarted one is cut short).
    const double seconds = (t.last_t - t.first_t) / 1e6;
    const double cpu_s = t.last.cpu_seconds - t.first.cpu_seconds;
    nlohmann::json pj = {{"cpu_percent", round1(seconds > 0 ? cpu_s / seconds * 100.0 : 0.0)},
                         {"rss_mb_max", round1(t.rss_max)}};
    auto ch = kOutputChannel.find(name);
    if (ch != kOutputChannel.end() && seconds > 0) {
      // Messages it published in the sampled span, from the bench's own count over the window.
      const auto published_it = recorder.published.find(ch->second);
      const int64_t in_window = published_it == recorder.published.end() ? 0 : published_it->second;
      const double published = in_window * seconds / duration;
      pj["cpu_ms_per_message"] = round1(bench::cpuMsPerMessage(cpu_s, static_cast<int64_t>(std::llround(published))));
    }
    if (in_process.contains(name)) pj["in_process"] = in_process[name];
    out[name] = pj;
  }
  return out;
}

/// One measured run of the pipeline in `mode` at `rate` ("0" = flat out): start every module,
/// record the stamps of every stage's messages, sample the processes every 0.5 s in the window,
/// stop them, and return the run's record.
nlohmann::json measureRun(lcm::LCM& lcm, const std::string& url, const BenchOptions& o,
                          const launcher::PipelineConfig& base, const std::string& mode, const std::string& rate,
                          const nlohmann::json& in_process) {
  const std::vector<std::string> stages = {kFrameChannel, kCloudChannel, kSegmentsChannel, kDetectionsChannel};
  const std::string label = mode + "-" + (rate == "0" ? std::string("flat-out") : rate + "hz");
  launcher::PipelineConfig config = base;
  config.log_dir = o.out_dir + "/" + label;
  for (auto& m : config.modules)
    m.command = launcher::expandCommand(m.command, {{"mode", mode}, {"rate", rate}, {"source", o.source},
                                                    {"log_dir", config.log_dir},
                                                    {"pace_by", rate == "0" ? kDetectionsChannel : "none"},
                                                    {"in_flight", std::to_string(o.in_flight)}});
  bench::StageTimes times(stages);
  Recorder recorder;
  recorder.times = &times;
  const double load_start = bench::loadAverage1();
  std::vector<lcm::Subscription*> subs;
  for (const std::string& channel : stages) {
    subs.push_back(lcm.subscribe(channel, &Recorder::handle, &recorder));
    subs.back()->setQueueCapacity(100);  // the bench must not be the one dropping
  }
  std::cout << "rgbd-bench: " << label << " ..." << std::flush;
  std::vector<std::string> env = {"LCM_DEFAULT_URL=" + url};
  if (!o.tunables.empty()) env.push_back("GLIBC_TUNABLES=" + o.tunables);
  launcher::Supervisor supervisor(config, o.configFolder(), selfBinDir(), env);
  supervisor.startAll();
  const int64_t start = nowMicros(), measure_from = start + static_cast<int64_t>(o.warmup * 1e6),
                measure_to = measure_from + static_cast<int64_t>(o.duration * 1e6);
  recorder.count_from = measure_from;
  recorder.count_to = measure_to;
  std::map<std::string, ProcessTrack> tracks;
  int64_t next_sample = measure_from;
  while (nowMicros() < measure_to + static_cast<int64_t>(o.tail * 1e6) && supervisor.processes().size()) {
    lcm.handleTimeout(20);
    for (const std::string& e : supervisor.poll(nowMicros())) std::cout << "\n  " << e;
    const int64_t now = nowMicros();
    if (now < next_sample || now > measure_to) continue;
    if (const bench::ProcessSample self = bench::sampleProcess(getpid()); self.ok) tracks["rgbd-bench"].add(self, now);
    for (const auto& p : supervisor.processes()) {
      if (p.pid <= 0) continue;
      if (const bench::ProcessSample s = bench::sampleProcess(p.pid); s.ok) tracks[p.spec.name].add(s, now);
    }
    next_sample = now + 500000;
  }
  supervisor.stopAll();
  for (auto* s : subs) lcm.unsubscribe(s);
  nlohmann::json run;
  run["mode"] = mode;
  run["rate"] = rate == "0" ? "flat out, " + std::to_string(o.in_flight) + " in flight" : rate + " Hz";
  run["source"] = o.source;
  if (rate == "0") run["in_flight"] = o.in_flight;
  run["glibc_tunables"] = o.tunables;
  run["result"] = times.summary(measure_from, measure_to);
  run["stage_order"] = nlohmann::json::array();
  for (size_t i = 1; i < stages.size(); ++i) run["stage_order"].push_back(stages[i - 1] + " -> " + stages[i]);
  run["load_start"] = std::round(load_start * 100) / 100;
  run["load_end"] = std::round(bench::loadAverage1() * 100) / 100;
  run["published"] = recorder.published;
  run["processes"] = processFigures(tracks, recorder, o.duration, in_process);
  std::cout << " " << run["result"]["throughput_hz"].get<double>() << " Hz out, end-to-end p99 "
            << run["result"]["end_to_end"]["p99_ms"] << " ms" << std::endl;
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rgbd-bench: throughput, latency percentiles, drops, CPU and memory of the pipeline, per stage and end "
               "to end, at 30 Hz and flat out, fast and paper mode"};
  BenchOptions o;
  addOptions(app, o);
  if (int rc = parseCommandLine(app, argc, argv); rc >= 0) return rc;
  keepFreedMemory();  // the heap as the nodes set theirs, for the stages run in process

  launcher::PipelineConfig base;
  try {
    base = launcher::loadPipelineConfig(o.pipeline_file);
  } catch (const std::exception& e) {
    std::cerr << "rgbd-bench: " << e.what() << "\n";
    return 2;
  }
  for (const std::string& m : split(o.modes))
    if (m != "fast" && m != "paper") {
      std::cerr << "rgbd-bench: --modes: '" << m << "' is neither fast nor paper\n";
      return 2;
    }
  if (o.private_network) {
    if (const std::string why = launcher::enterPrivateNetwork(); !why.empty()) {
      std::cerr << "rgbd-bench: " << why << "; pass --host-network\n";
      return 1;
    }
  }
  const std::string url = resolveLcmUrl(o.lcm_url);
  setenv("LCM_DEFAULT_URL", url.c_str(), 1);
  fs::create_directories(o.out_dir);
  if (o.source.empty()) {
    try {
      o.source = "tum:" + generatedSequence(o.out_dir, selfBinDir());
    } catch (const std::exception& e) {
      std::cerr << "rgbd-bench: " << e.what() << "\n";
      return 1;
    }
  }
  nlohmann::json runs = nlohmann::json::array();
  try {
    lcm::LCM lcm(url);
    if (!lcm.good()) throw std::runtime_error("cannot open LCM URL " + url);
    for (const std::string& mode : split(o.modes)) {
      const nlohmann::json in_process = inProcessFigures(o.source, mode, o.in_process_frames, o.configFolder());
      for (const std::string& rate : split(o.rates)) runs.push_back(measureRun(lcm, url, o, base, mode, rate, in_process));
    }
  } catch (const std::exception& e) {
    std::cerr << "\nrgbd-bench: " << e.what() << "\n";
    return 1;
  }
  std::ofstream(o.out_dir + "/bench.json") << nlohmann::json{{"runs", runs}}.dump(2) << "\n";
  const std::string table = bench::sideBySideTable(runs) + "\n" + bench::markdownTable(runs);
  std::ofstream(o.out_dir + "/bench.md") << table;
  std::cout << "\n" << table << "\nrgbd-bench: wrote " << o.out_dir << "/bench.json and bench.md\n";
  return 0;
}
