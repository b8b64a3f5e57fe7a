#pragma once
// The LCM skeleton every module's main.cpp uses: URL resolution, clean exit on
// SIGINT/SIGTERM, bounded subscriptions that decode and validate every message
// (a malformed one is counted and dropped), and a status heartbeat.
#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdint>
#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <memory>
#include <string>
#include <type_traits>

#include "rgbd/message_validation.hpp"

namespace rgbd {

/// Multicast on the machine itself (ttl=0 never leaves the host) with a 4 MiB
/// receive buffer: without it a 640x480 raw frame over udpm is lost half the time.
inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";

/// Default channel names (all configurable per module).
inline constexpr const char* kFrameChannel = "RGBD_FRAME";
inline constexpr const char* kCloudChannel = "RGBD_CLOUD";
inline constexpr const char* kSegmentsChannel = "RGBD_SEGMENTS";
inline constexpr const char* kDetectionsChannel = "RGBD_DETECTIONS";
inline constexpr const char* kStatusChannel = "RGBD_STATUS";

template <class T, class = void>
struct HasSeq : std::false_type {};
template <class T>
struct HasSeq<T, std::void_t<decltype(std::declval<T>().seq)>> : std::true_type {};

/// Sets the process's malloc to keep freed memory for reuse (mallopt). A node allocates
/// and frees megabytes a frame (decoded images, clouds, messages); with glibc's defaults
/// each was handed back to the kernel, and the next frame paid fresh page faults: 25-30 %
/// of a node's CPU, 450 faults a frame in hog-detector, a JPEG decode 7.2 ms instead of
/// 1.3 on a VM. The footprint stays at its high-water mark, reached in the first frames.
/// LcmNode calls it; call it in a program that runs the stages without one.
void keepFreedMemory();

/// Microseconds since the Unix epoch.
int64_t nowMicros();

/// --lcm-url if given, else $LCM_DEFAULT_URL, else kDefaultLcmUrl.
std::string resolveLcmUrl(const std::string& flag_value);

struct NodeOptions {
  std::string module;                        ///< e.g. "cloud-filter"
  std::string lcm_url;                       ///< "" = resolveLcmUrl("")
  std::string status_channel = kStatusChannel;
  double status_period_s = 1.0;              ///< heartbeat period, seconds
};

/// Adds --lcm-url and --status-channel to a module's command line.
void addNodeOptions(CLI::App& app, NodeOptions& options);

/// Counters of a node, exposed for its status message and for tests.
struct NodeCounters {
  int64_t received = 0;
  int64_t published = 0;
  int64_t dropped = 0;
  int64_t rejected = 0;
  std::map<std::string, int64_t> rejected_by_channel;
  std::string last_error;
};

class LcmNode {
 public:
  /// Opens the LCM URL; throws std::runtime_error naming the URL when it cannot.
  /// Also calls keepFreedMemory().
  explicit LcmNode(NodeOptions options);
  ~LcmNode();
  LcmNode(const LcmNode&) = delete;
  LcmNode& operator=(const LcmNode&) = delete;

  /// Subscribes to `channel` for messages of type T. `queue_capacity` bounds
  /// LCM's queue (1-2 for frame streams: a slow handler then works on the
  /// latest frames). Messages that fail to decode or validate are counted as
  /// rejected and never reach the handler. With `track_sequence`, gaps in the
  /// messages' `seq` count as dropped frames.
  template <class T>
  void subscribe(const std::string& channel, std::function<void(const T&)> handler, int queue_capacity = 2,
                 bool track_sequence = true);

  /// Encodes and publishes; counts it, and the latency from the receipt of the
  /// input being handled (if any) and the age since the message's capture time.
  template <class T>
  void publish(const std::string& channel, const T& msg);
  /// The same for an output made off the LCM thread from an input received at
  /// `received_utime` (handlingSince() when it was received; -1: unknown).
  template <class T>
  void publish(const std::string& channel, const T& msg, int64_t received_utime);

  /// Handles messages for up to `timeout_ms` and sends the heartbeat when due.
  void spinOnce(int timeout_ms = 50);
  /// spinOnce until SIGINT/SIGTERM (or requestStop, or the end of a file:// log), then
  /// sends a last heartbeat (STOPPING) and logs the counters. Returns 0: a stop is
  /// the normal end of a node, and main can return it as the exit code.
  int run();
  /// False once SIGINT or SIGTERM arrived (or requestStop was called) since the
  /// newest LcmNode of the process was made.
  bool ok() const;
  static void requestStop();

  void countDropped(int64_t frames) { counters_.dropped += frames; }
  /// Counts a message of `channel` as rejected (also one that validated but whose
  /// payload cannot be used) and logs why, at most once a second per channel.
  void reject(const std::string& channel, const std::string& reason);
  void reportError(const std::string& error);
  /// Receipt time (us since the epoch) of the message being handled; -1 outside a handler.
  int64_t handlingSince() const { return handling_since_; }
  void setState(int8_t state) { state_ = state; }
  const NodeCounters& counters() const { return counters_; }
  lcm::LCM& lcm() { return *lcm_; }
  /// Sends the heartbeat now.
  void publishStatus();

 private:
  void noteSequence(const std::string& channel, int64_t seq);
  void notePublished(int64_t capture_utime, int64_t received_utime);
  void subscribeRaw(const std::string& channel, int queue_capacity,
                    std::function<void(const lcm::ReceiveBuffer*, const std::string&)> fn);

  NodeOptions options_;
  std::string url_;
  std::string host_;
  std::unique_ptr<lcm::LCM> lcm_;
  NodeCounters counters_;
  int8_t state_;
  int64_t handling_since_ = -1;  // receipt time of the message being handled
  int64_t last_receive_error_log_ = 0;
  std::map<std::string, int64_t> last_seq_;
  std::map<std::string, int64_t> last_reject_log_;
  struct RawHandler {
    std::function<void(const lcm::ReceiveBuffer*, const std::string&)> fn;
    void handle(const lcm::ReceiveBuffer* rbuf, const std::string& channel) { fn(rbuf, channel); }
  };
  std::vector<std::unique_ptr<RawHandler>> raw_handlers_;
  // Period statistics for the heartbeat.
  int64_t period_start_ = 0;
  int64_t next_status_ = 0;
  int64_t period_received_ = 0;
  int64_t period_published_ = 0;
  double period_latency_sum_ms_ = 0, period_latency_max_ms_ = 0, period_age_sum_ms_ = 0;
  int64_t period_latency_n_ = 0, period_age_n_ = 0;
};

template <class T>
void LcmNode::subscribe(const std::string& channel, std::function<void(const T&)> handler, int queue_capacity,
                        bool track_sequence) {
  subscribeRaw(channel, queue_capacity,
               [this, handler, track_sequence](const lcm::ReceiveBuffer* rbuf, const std::string& chan) {
                 T msg;
                 const std::string reason = decodeAndValidate(rbuf->data, rbuf->data_size, msg);
                 if (!reason.empty()) {
                   reject(chan, reason);
                   return;
                 }
                 if constexpr (HasSeq<T>::value) {
                   if (track_sequence) noteSequence(chan, msg.seq);
                 }
                 handler(msg);
               });
}

template <class T>
void LcmNode::publish(const std::string& channel, const T& msg) {
  if (lcm_->publish(channel, &msg) != 0) {
    reportError("publish on " + channel + " failed");
    return;
  }
  notePublished(msg.utime, handling_since_);
}

template <class T>
void LcmNode::publish(const std::string& channel, const T& msg, int64_t received_utime) {
  if (lcm_->publish(channel, &msg) != 0) {
    reportError("publish on " + channel + " failed");
    return;
  }
  notePublished(msg.utime, received_utime);
}

}  // namespace rgbd
