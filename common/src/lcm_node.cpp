#include "rgbd/lcm_node.hpp"

#include <malloc.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>

namespace rgbd {
namespace {

std::atomic<bool> g_stop{false};

extern "C" void onStopSignal(int) { g_stop.store(true); }

void installSignalHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
}

std::string hostName() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof(buf) - 1) != 0) return "unknown";
  return buf;
}

}  // namespace

void keepFreedMemory() {
  mallopt(M_MMAP_THRESHOLD, 64 << 20);   // blocks up to 64 MiB come from the heap
  mallopt(M_TRIM_THRESHOLD, 256 << 20);  // and the heap keeps up to 256 MiB free at its top
}

int64_t nowMicros() {
  using namespace std::chrono;
  return duration_cast<microseconds>(system_clock::now().time_since_epoch()).count();
}

std::string resolveLcmUrl(const std::string& flag_value) {
  if (!flag_value.empty()) return flag_value;
  if (const char* env = std::getenv("LCM_DEFAULT_URL"); env && *env) return env;
  return kDefaultLcmUrl;
}

void addNodeOptions(CLI::App& app, NodeOptions& options) {
  app.add_option("--lcm-url", options.lcm_url,
                 std::string("LCM URL (default: $LCM_DEFAULT_URL, else ") + kDefaultLcmUrl + ")");
  app.add_option("--status-channel", options.status_channel, "Channel of the once-a-second status heartbeat")
      ->capture_default_str();
  app.add_option("--status-period", options.status_period_s, "Heartbeat period, seconds")
      ->capture_default_str()
      ->check(CLI::Range(0.05, 3600.0));
}

LcmNode::LcmNode(NodeOptions options)
    : options_(std::move(options)), url_(resolveLcmUrl(options_.lcm_url)), host_(hostName()),
      state_(status_t::STATE_WAITING) {
  // A program has one node; a new one starts unstopped, so that tests can run several
  // in one process after one of them requested a stop (the handlers come after it).
  g_stop.store(false);
  installSignalHandlers();
  keepFreedMemory();
  lcm_ = std::make_unique<lcm::LCM>(url_);
  if (!lcm_->good()) throw std::runtime_error("cannot open LCM URL '" + url_ + "'");
  period_start_ = nowMicros();
  next_status_ = period_start_ + static_cast<int64_t>(options_.status_period_s * 1e6);
  spdlog::info("{}: LCM {} (pid {})", options_.module, url_, getpid());
}

LcmNode::~LcmNode() = default;

bool LcmNode::ok() const { return !g_stop.load(); }

void LcmNode::requestStop() { g_stop.store(true); }

void LcmNode::subscribeRaw(const std::string& channel, int queue_capacity,
                           std::function<void(const lcm::ReceiveBuffer*, const std::string&)> fn) {
  raw_handlers_.push_back(std::make_unique<RawHandler>(RawHandler{
      [this, fn = std::move(fn)](const lcm::ReceiveBuffer* rbuf, const std::string& chan) {
        ++counters_.received;
        ++period_received_;
        if (state_ == status_t::STATE_WAITING) state_ = status_t::STATE_OK;
        handling_since_ = nowMicros();
        fn(rbuf, chan);
        handling_since_ = -1;
      }}));
  lcm::Subscription* sub = lcm_->subscribe(channel, &RawHandler::handle, raw_handlers_.back().get());
  if (sub == nullptr) throw std::runtime_error("cannot subscribe to channel '" + channel + "'");
  if (queue_capacity > 0) sub->setQueueCapacity(queue_capacity);
}

void LcmNode::reject(const std::string& channel, const std::string& reason) {
  ++counters_.rejected;
  ++counters_.rejected_by_channel[channel];
  counters_.last_error = "rejected on " + channel + ": " + reason;
  const int64_t now = nowMicros();
  int64_t& last = last_reject_log_[channel];
  if (now - last > 1000000) {  // at most one line a second per channel
    spdlog::warn("{}: {} (rejected so far: {})", options_.module, counters_.last_error, counters_.rejected);
    last = now;
  }
}

void LcmNode::noteSequence(const std::string& channel, int64_t seq) {
  auto it = last_seq_.find(channel);
  if (it != last_seq_.end() && seq > it->second + 1) counters_.dropped += seq - it->second - 1;
  last_seq_[channel] = seq;  // a smaller seq is a restarted source or a replayed log: start over
}

void LcmNode::notePublished(int64_t capture_utime, int64_t received_utime) {
  ++counters_.published;
  ++period_published_;
  const int64_t now = nowMicros();
  if (received_utime >= 0) {
    const double ms = (now - received_utime) / 1000.0;
    period_latency_sum_ms_ += ms;
    period_latency_max_ms_ = std::max(period_latency_max_ms_, ms);
    ++period_latency_n_;
  }
  if (capture_utime > 0 && capture_utime <= now) {
    period_age_sum_ms_ += (now - capture_utime) / 1000.0;
    ++period_age_n_;
  }
  if (state_ == status_t::STATE_WAITING) state_ = status_t::STATE_OK;
}

void LcmNode::reportError(const std::string& error) {
  counters_.last_error = error;
  spdlog::warn("{}: {}", options_.module, error);
}

void LcmNode::publishStatus() {
  const int64_t now = nowMicros();
  const double seconds = std::max(1e-6, (now - period_start_) / 1e6);
  status_t s;
  s.utime = now;
  s.pid = static_cast<int32_t>(getpid());
  s.state = ok() ? state_ : status_t::STATE_STOPPING;
  s.input_hz = static_cast<float>(period_received_ / seconds);
  s.output_hz = static_cast<float>(period_published_ / seconds);
  s.latency_ms = period_latency_n_ ? static_cast<float>(period_latency_sum_ms_ / period_latency_n_) : 0.0f;
  s.latency_max_ms = static_cast<float>(period_latency_max_ms_);
  s.age_ms = period_age_n_ ? static_cast<float>(period_age_sum_ms_ / period_age_n_) : 0.0f;
  s.received = counters_.received;
  s.published = counters_.published;
  s.dropped = counters_.dropped;
  s.rejected = counters_.rejected;
  s.module = options_.module;
  s.host = host_;
  s.last_error = counters_.last_error;
  lcm_->publish(options_.status_channel, &s);
  period_start_ = now;
  period_received_ = period_published_ = 0;
  period_latency_sum_ms_ = period_latency_max_ms_ = period_age_sum_ms_ = 0;
  period_latency_n_ = period_age_n_ = 0;
}

void LcmNode::spinOnce(int timeout_ms) {
  int64_t now = nowMicros();
  const int64_t until_status_ms = std::max<int64_t>(0, (next_status_ - now) / 1000);
  const int wait = static_cast<int>(std::min<int64_t>(timeout_ms, until_status_ms));
  if (lcm_->handleTimeout(wait) < 0 && ok()) {
    // The file:// provider says -1 at the end of its log: an offline run is over.
    if (url_.rfind("file://", 0) == 0) {
      spdlog::info("{}: end of the log {}", options_.module, url_);
      requestStop();
      return;
    }
    // Anything else: say so at most once a second and wait, rather than spin.
    const int64_t now_us = nowMicros();
    if (now_us - last_receive_error_log_ > 1000000) {
      reportError("LCM receive failed on " + url_);
      last_receive_error_log_ = now_us;
    }
    usleep(static_cast<useconds_t>(std::max(wait, 1)) * 1000);
  }
  now = nowMicros();
  if (now >= next_status_) {
    publishStatus();
    next_status_ = now + static_cast<int64_t>(options_.status_period_s * 1e6);
  }
}

int LcmNode::run() {
  while (ok()) spinOnce(100);
  publishStatus();  // a last heartbeat that says STOPPING
  spdlog::info("{}: stopping; received {}, published {}, dropped {}, rejected {}", options_.module,
               counters_.received, counters_.published, counters_.dropped, counters_.rejected);
  return 0;
}

}  // namespace rgbd
