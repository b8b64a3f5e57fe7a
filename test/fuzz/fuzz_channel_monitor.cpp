// rgbd-monitor's (and rgbd-launch's) view of the wire: arbitrary bytes on a
// channel are classified by fingerprint, decoded and validated, and counted.
// The first byte picks a fingerprint to put in front (or none), so the fuzzer
// reaches every type's decoder through the classification.
#include <cstdint>
#include <vector>

#include "rgbd/message_validation.hpp"
#include "rgbd/monitor/channel_monitor.hpp"

using namespace rgbd;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const int64_t hashes[] = {frame_t::getHash(), point_cloud_t::getHash(), segment_list_t::getHash(),
                                   detection_list_t::getHash(), status_t::getHash()};
  const uint8_t which = data[0] % 6;
  std::vector<uint8_t> buf;
  if (which < 5) {
    const auto h = static_cast<uint64_t>(hashes[which]);
    for (int i = 0; i < 8; ++i) buf.push_back(static_cast<uint8_t>(h >> (56 - 8 * i)));
  }
  buf.insert(buf.end(), data + 1, data + size);
  monitor::ChannelMonitor m;
  m.add("FUZZ", buf.data(), buf.size(), 1);
  m.add("FUZZ", buf.data(), buf.size(), 2);
  (void)m.table();
  (void)m.summary().dump();  // status text is validated as UTF-8, so a plain dump must not throw
  return 0;
}
