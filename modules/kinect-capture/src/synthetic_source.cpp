// The project's generated scenes as a frame source: "synthetic:NAME" plays one
// preset of rgbd-synth, "synthetic:suite" all of them in turn; options after
// '?' as in "synthetic:seg09-floor?seed=3&frames=100".
#include <algorithm>
#include <map>
#include <sstream>

#include "rgbd/capture/frame_source.hpp"
#include "rgbd/synth/generator.hpp"

namespace rgbd::capture {
namespace {

class SyntheticSource : public FrameSource {
 public:
  SyntheticSource(std::vector<std::string> presets, uint64_t seed, int frames, const SourceOptions& options)
      : presets_(std::move(presets)), seed_(seed), frames_(frames), loop_(options.loop) {}

  bool next(RgbdFrame& frame) override {
    while (true) {
      if (!generator_) {
        if (preset_index_ >= presets_.size()) {
          if (!loop_) return false;
          preset_index_ = 0;
        }
        synth::SequenceSpec spec = synth::preset(presets_[preset_index_]);
        if (frames_ > 0) spec.frames = frames_;
        generator_ = std::make_unique<synth::SequenceGenerator>(spec, seed_);
        frame_index_ = 0;
      }
      if (frame_index_ < generator_->size()) {
        synth::SynthFrame f = generator_->render(frame_index_++);
        frame = std::move(f.frame);
        // Capture times run on across sequences and loops, one frame period apart.
        frame.utime = first_utime_ + static_cast<int64_t>(count_ * 1e6 / generator_->spec().frame_rate);
        frame.seq = count_++;
        frame.source = "synthetic:" + presets_[preset_index_];
        return true;
      }
      generator_.reset();
      ++preset_index_;
    }
  }
  std::string name() const override { return "synthetic"; }

 private:
  std::vector<std::string> presets_;
  uint64_t seed_;
  int frames_;
  bool loop_;
  size_t preset_index_ = 0;
  int frame_index_ = 0;
  int64_t count_ = 0;
  int64_t first_utime_ = synth::SequenceSpec{}.start_utime;
  std::unique_ptr<synth::SequenceGenerator> generator_;
};

}  // namespace

std::unique_ptr<FrameSource> makeSyntheticSource(const std::string& rest, const SourceOptions& options) {
  const auto q = rest.find('?');
  const std::string name = rest.substr(0, q);
  uint64_t seed = 1;
  int frames = 0;
  if (q != std::string::npos) {
    std::stringstream params(rest.substr(q + 1));
    for (std::string kv; std::getline(params, kv, '&');) {
      const auto eq = kv.find('=');
      const std::string key = kv.substr(0, eq), value = eq == std::string::npos ? "" : kv.substr(eq + 1);
      try {
        if (key == "seed") seed = std::stoull(value);
        else if (key == "frames") frames = std::stoi(value);
        else throw SourceError("synthetic:" + rest + ": unknown option '" + key + "' (seed, frames)");
      } catch (const std::logic_error&) {
        throw SourceError("synthetic:" + rest + ": '" + key + "' needs a number");
      }
    }
  }
  const std::vector<std::string> known = synth::presetNames();
  std::vector<std::string> presets;
  if (name == "suite" || name.empty()) {
    presets = known;
  } else if (std::find(known.begin(), known.end(), name) != known.end()) {
    presets = {name};
  } else {
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    throw SourceError("synthetic:" + name + ": no such preset (suite, " + list + ")");
  }
  return std::make_unique<SyntheticSource>(presets, seed, frames, options);
}

}  // namespace rgbd::capture
