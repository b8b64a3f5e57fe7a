#pragma once
// Works on the newest input only, on a thread of its own, while the node's
// main thread keeps receiving. LCM's bounded subscription queue drops the
// *newest* message when full, so a node that takes longer than a frame period
// (paper mode, ~1 s a frame) otherwise works on a frame that waited its whole
// processing time in the queue: latency about twice the processing time
// (rgbd-bench: 7 s from frame to cloud in paper mode). Here the main thread
// drains LCM continuously and hands over only the latest input; the older one
// still waiting is replaced (and counted by the caller as dropped).
//
// All LCM calls stay on the main thread: it offer()s inputs from its handler
// and collects results with takeResult() between spins.
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>

namespace rgbd {

template <class In, class Out>
class LatestWorker {
 public:
  struct Result {
    Out out;
    std::string error;  ///< non-empty: the work threw this
    In input;           ///< the input it came from
  };

  /// `work` runs on the worker thread, one input at a time.
  explicit LatestWorker(std::function<Out(const In&)> work) : work_(std::move(work)), thread_([this] { loop(); }) {}
  ~LatestWorker() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  LatestWorker(const LatestWorker&) = delete;
  LatestWorker& operator=(const LatestWorker&) = delete;

  /// Queues `in` as the next input; true when it replaced one not yet started.
  bool offer(In in) {
    bool replaced;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      replaced = pending_.has_value();
      pending_ = std::move(in);
    }
    wake_.notify_one();
    return replaced;
  }

  /// The result of a finished input, if any (oldest first; at most one waits).
  std::optional<Result> takeResult() {
    std::optional<Result> r;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      r = std::move(done_);
      done_.reset();
    }
    if (r) wake_.notify_one();  // an input held back by this result may start
    return r;
  }

  /// True while an input is waiting or being worked on, or a result waits to be taken.
  bool busy() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return pending_.has_value() || working_ || done_.has_value();
  }

 private:
  void loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      // A result not yet taken holds the next one back: results go out in order, none is lost.
      wake_.wait(lock, [this] { return stop_ || (pending_.has_value() && !done_.has_value()); });
      if (stop_) return;
      In in = std::move(*pending_);
      pending_.reset();
      working_ = true;
      lock.unlock();
      Result r;
      try {
        r.out = work_(in);
      } catch (const std::exception& e) {
        r.error = e.what();
      }
      r.input = std::move(in);
      lock.lock();
      working_ = false;
      done_ = std::move(r);
    }
  }

  std::function<Out(const In&)> work_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<In> pending_;
  std::optional<Result> done_;
  bool working_ = false, stop_ = false;
  std::thread thread_;  // last: starts after the members it uses exist
};

}  // namespace rgbd
