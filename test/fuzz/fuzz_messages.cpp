// Every message decoder and validator, and the decoders behind them (JPEG,
// zlib, label images), on arbitrary bytes. The first byte picks the type; the
// fingerprint is put in front so the fuzzer reaches the field decoders.
#include <cstdint>
#include <vector>

#include "rgbd/compression.hpp"
#include "rgbd/frame_codec.hpp"
#include "rgbd/message_validation.hpp"
#include "rgbd/detection.hpp"
#include "rgbd/network_evidence.hpp"
#include "rgbd/segmentation.hpp"

using namespace rgbd;

namespace {

template <class T>
std::vector<uint8_t> withFingerprint(const uint8_t* data, size_t size) {
  std::vector<uint8_t> buf(8 + size);
  const uint64_t h = static_cast<uint64_t>(T::getHash());
  for (int i = 0; i < 8; ++i) buf[i] = static_cast<uint8_t>(h >> (56 - 8 * i));
  std::copy(data, data + size, buf.begin() + 8);
  return buf;
}

template <class T, class Use>
void run(const uint8_t* data, size_t size, Use use) {
  const std::vector<uint8_t> buf = withFingerprint<T>(data, size);
  T msg;
  if (decodeAndValidate(buf.data(), buf.size(), msg).empty()) use(msg);
  T raw;  // also the bytes as they came, fingerprint and all
  decodeAndValidate(data, size, raw);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t which = data[0] % 6;
  ++data;
  --size;
  try {
    switch (which) {
      case 0: run<frame_t>(data, size, [](const frame_t& m) { decodeFrame(m); }); break;
      case 1: run<point_cloud_t>(data, size, [](const point_cloud_t&) {}); break;
      case 2: run<segment_list_t>(data, size, [](const segment_list_t& m) { fromMessage(m); }); break;
      case 3: run<detection_list_t>(data, size, [](const detection_list_t& m) { fromMessage(m); }); break;
      case 4:
        run<segment_evidence_list_t>(data, size, [](const segment_evidence_list_t& m) { toMessage(fromMessage(m)); });
        break;
      default: run<status_t>(data, size, [](const status_t&) {}); break;
    }
  } catch (const CodecError&) {
    // A validated message whose payload does not decode: the documented outcome.
  }
  return 0;
}
