// Every message type: a good message passes; truncated, wrong-size and
// unknown-enum variants are rejected with a reason, never a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "rgbd/frame_codec.hpp"
#include "rgbd/message_validation.hpp"
#include "rgbd/segmentation.hpp"
#include "test_messages.hpp"

using namespace rgbd;
using namespace rgbd::test;

namespace {

template <class T>
std::vector<uint8_t> encode(const T& msg) {
  std::vector<uint8_t> buf(msg.getEncodedSize());
  msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return buf;
}

template <class T>
std::string decodeReason(const std::vector<uint8_t>& buf) {
  T out;
  return decodeAndValidate(buf.data(), buf.size(), out);
}

// Overwrites the big-endian int32 at `offset` of an encoding.
void poke32(std::vector<uint8_t>& buf, size_t offset, int32_t value) {
  for (int i = 0; i < 4; ++i) buf[offset + i] = static_cast<uint8_t>(static_cast<uint32_t>(value) >> (24 - 8 * i));
}

int32_t peek32(const std::vector<uint8_t>& buf, size_t offset) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v = (v << 8) | buf[offset + i];
  return static_cast<int32_t>(v);
}

template <class T>
void expectTruncationsRejected(const T& good) {
  const std::vector<uint8_t> buf = encode(good);
  ASSERT_EQ(decodeReason<T>(buf), "");
  for (size_t cut : {size_t(0), size_t(4), size_t(9), buf.size() / 3, buf.size() / 2, buf.size() - 1}) {
    std::vector<uint8_t> shorter(buf.begin(), buf.begin() + static_cast<long>(cut));
    EXPECT_NE(decodeReason<T>(shorter), "") << T::getTypeName() << " cut to " << cut << " bytes";
  }
  std::vector<uint8_t> longer = buf;
  longer.push_back(0);
  EXPECT_NE(decodeReason<T>(longer), "") << T::getTypeName() << " with a trailing byte";
}

}  // namespace

TEST(Validation, GoodMessagesOfEveryTypePass) {
  EXPECT_EQ(validate(makeFrame(64, 48, true)), "");
  EXPECT_EQ(validate(makeFrame(64, 48, false)), "");
  EXPECT_EQ(validate(makeCloud()), "");
  EXPECT_EQ(validate(makeSegments()), "");
  EXPECT_EQ(validate(makeDetections()), "");
  EXPECT_EQ(validate(makeStatus()), "");
  EXPECT_EQ(validate(makeEvidence()), "");
}

// fuzz_messages found it: with a label step near INT32_MAX, frame_width + step - 1
// overflowed and matched a negative label width, and decoding the labels threw from cv::Mat.
TEST(Validation, HugeLabelStepIsRejected) {
  segment_list_t m = makeSegments();
  m.label_step = 2147483647;
  m.label_width = static_cast<int32_t>(static_cast<uint32_t>(m.frame_width) + 2147483646u) / m.label_step;
  m.label_height = static_cast<int32_t>(static_cast<uint32_t>(m.frame_height) + 2147483646u) / m.label_step;
  EXPECT_NE(validate(m).find("label_step"), std::string::npos) << validate(m);
  m.label_step = 8193;
  EXPECT_NE(validate(m).find("label_step"), std::string::npos) << validate(m);
}

TEST(Validation, TruncatedMessagesAreRejected) {
  expectTruncationsRejected(makeFrame(64, 48, true));
  expectTruncationsRejected(makeCloud());
  expectTruncationsRejected(makeSegments());
  expectTruncationsRejected(makeDetections());
  expectTruncationsRejected(makeStatus());
  expectTruncationsRejected(makeEvidence());
}

TEST(Validation, WrongFingerprintIsRejected) {
  const std::vector<uint8_t> buf = encode(makeStatus());
  const std::string reason = decodeReason<frame_t>(buf);
  EXPECT_NE(reason.find("fingerprint"), std::string::npos) << reason;
}

// The offsets checkDeclaredSizes reads must be where the encoder writes the counts.
TEST(Validation, DeclaredSizeOffsetsMatchTheEncoding) {
  const auto frame = encode(makeFrame(64, 48, false));
  EXPECT_EQ(peek32(frame, 66), 64 * 48 * 3);
  EXPECT_EQ(peek32(frame, 70), 64 * 48 * 2);
  const point_cloud_t cloud = makeCloud();
  const auto cloud_buf = encode(cloud);
  EXPECT_EQ(peek32(cloud_buf, 78), cloud.num_points);
  EXPECT_EQ(peek32(cloud_buf, 82), cloud.num_xy);
  EXPECT_EQ(peek32(cloud_buf, 86), cloud.num_normals);
  const point_cloud_t grid = makeGridCloud();
  EXPECT_EQ(peek32(encode(grid), 90), grid.num_packed_normals);
  EXPECT_EQ(peek32(encode(grid), 82), 0);
  const segment_list_t seg = makeSegments();
  const auto seg_buf = encode(seg);
  EXPECT_EQ(peek32(seg_buf, 46), seg.label_size);
  EXPECT_EQ(peek32(seg_buf, 50), seg.num_segments);
  EXPECT_EQ(segment_t()._getEncodedSizeNoHash(), 68);
  const detection_list_t det = makeDetections();
  EXPECT_EQ(peek32(encode(det), 28), det.num_detections);
  // Strings: frame_t.source right after the fixed prefix, status_t.module at 73.
  const frame_t f = makeFrame(64, 48, false);
  EXPECT_EQ(peek32(frame, 74), static_cast<int32_t>(f.source.size() + 1));
  const status_t st = makeStatus();
  EXPECT_EQ(peek32(encode(st), 73), static_cast<int32_t>(st.module.size() + 1));
  EXPECT_EQ(detection_t()._getEncodedSizeNoHash(), 61);
  const segment_evidence_list_t ev = makeEvidence();
  const auto ev_buf = encode(ev);
  EXPECT_EQ(peek32(ev_buf, 32), ev.num_evidence);
  EXPECT_EQ(peek32(ev_buf, 36), ev.embedding_length);
  EXPECT_EQ(peek32(ev_buf, 40), static_cast<int32_t>(ev.network.size() + 1));
  EXPECT_EQ(segment_evidence_t()._getEncodedSizeNoHash(), 32);
}

TEST(Validation, HugeOrNegativeDeclaredSizesAreRejectedBeforeAllocation) {
  auto frame = encode(makeFrame(64, 48, false));
  poke32(frame, 66, 2000000000);
  EXPECT_NE(decodeReason<frame_t>(frame).find("declares"), std::string::npos);
  poke32(frame, 66, -5);
  EXPECT_NE(decodeReason<frame_t>(frame).find("negative"), std::string::npos);
  auto cloud = encode(makeCloud());
  poke32(cloud, 78, 1 << 30);
  EXPECT_NE(decodeReason<point_cloud_t>(cloud), "");
  auto grid = encode(makeGridCloud());
  poke32(grid, 90, 1 << 28);
  EXPECT_NE(decodeReason<point_cloud_t>(grid).find("declares"), std::string::npos);
  auto seg = encode(makeSegments());
  poke32(seg, 50, 100000000);
  EXPECT_NE(decodeReason<segment_list_t>(seg), "");
  auto det = encode(makeDetections());
  poke32(det, 28, -1);
  EXPECT_NE(decodeReason<detection_list_t>(det), "");
  // Negative string lengths (found by fuzz_messages: LCM allocated ~4 GB for them).
  auto frame2 = encode(makeFrame(64, 48, false));
  poke32(frame2, 74, -100);
  EXPECT_NE(decodeReason<frame_t>(frame2).find("source string"), std::string::npos);
  auto status = encode(makeStatus());
  poke32(status, 73, -2);
  EXPECT_NE(decodeReason<status_t>(status).find("module string"), std::string::npos);
  auto ev = encode(makeEvidence());
  poke32(ev, 36, 1 << 20);  // embeddings of a million floats each
  EXPECT_NE(decodeReason<segment_evidence_list_t>(ev).find("embeddings of"), std::string::npos);
  ev = encode(makeEvidence());
  poke32(ev, 32, 1 << 24);
  EXPECT_NE(decodeReason<segment_evidence_list_t>(ev).find("declares"), std::string::npos);
  ev = encode(makeEvidence());
  poke32(ev, 40, -7);
  EXPECT_NE(decodeReason<segment_evidence_list_t>(ev).find("network string"), std::string::npos);
}

TEST(Validation, EvidenceWrongValues) {
  const NetworkEvidence good = fromMessage(makeEvidence());
  EXPECT_EQ(good.segments.size(), 3u);
  EXPECT_EQ(good.find(2)->crop, cv::Rect(5, 3, 64, 64));
  EXPECT_EQ(good.find(3)->embedding[0], 2.0f);
  EXPECT_EQ(good.find(4), nullptr);
  segment_evidence_list_t m = makeEvidence();
  m.evidence[1].segment_id = 1;
  EXPECT_NE(validate(m).find("repeated segment id"), std::string::npos) << validate(m);
  m = makeEvidence();
  m.evidence[0].backpack = 1.5f;
  EXPECT_NE(validate(m).find("outside [0, 1]"), std::string::npos) << validate(m);
  m = makeEvidence();
  m.embeddings[2][4] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(validate(m).find("not finite"), std::string::npos) << validate(m);
  m = makeEvidence();
  m.num_segments = 2;
  EXPECT_NE(validate(m).find("more evidence than segments"), std::string::npos) << validate(m);
  NetworkEvidence uneven = good;
  uneven.segments[1].embedding.pop_back();
  EXPECT_THROW(toMessage(uneven), std::invalid_argument);
}

TEST(Validation, FrameWrongSizesAndUnknownEnums) {
  frame_t m = makeFrame(64, 48, false);
  m.width = 65;  // raw colour no longer width*height*3
  EXPECT_NE(validate(m).find("raw colour"), std::string::npos) << validate(m);
  m = makeFrame(64, 48, false);
  m.color_encoding = 7;
  EXPECT_NE(validate(m).find("unknown colour encoding 7"), std::string::npos);
  m = makeFrame(64, 48, false);
  m.depth_encoding = -1;
  EXPECT_NE(validate(m).find("unknown depth encoding"), std::string::npos);
  m = makeFrame(64, 48, false);
  m.camera.fx = 0;
  EXPECT_NE(validate(m).find("focal"), std::string::npos);
  m = makeFrame(64, 48, false);
  m.width = 0;
  EXPECT_NE(validate(m), "");
  m = makeFrame(64, 48, true);
  m.color_data[0] = 0;  // not a JPEG
  EXPECT_NE(validate(m).find("JPEG"), std::string::npos);
}

TEST(Validation, CloudWrongSizesAndUnknownEnums) {
  point_cloud_t m = makeCloud();
  m.width += 1;
  EXPECT_NE(validate(m), "");
  m = makeCloud();
  m.filter_mode = 9;
  EXPECT_NE(validate(m).find("unknown filter mode"), std::string::npos);
  m = makeCloud();
  m.normal_x[0] = 3.0f;
  EXPECT_NE(validate(m).find("unit"), std::string::npos);
  m = makeCloud();
  m.height = 1;
  m.width = m.num_points;
  m.grid_step = 0;
  m.x[3] = std::nanf("");
  EXPECT_NE(validate(m).find("NaN"), std::string::npos);
  m = makeCloud();
  m.encoding = 7;
  EXPECT_NE(validate(m).find("unknown cloud encoding"), std::string::npos);
  m = makeCloud();
  m.num_xy = 0;
  EXPECT_NE(validate(m), "");
}

TEST(Validation, GridCloudIsCheckedToo) {
  EXPECT_EQ(validate(makeGridCloud()), "");
  point_cloud_t m = makeGridCloud();
  m.packed_normal_z[2] = 100;  // far from unit length
  EXPECT_NE(validate(m).find("unit"), std::string::npos);
  m = makeGridCloud();
  m.packed_normal_x[2] = m.packed_normal_y[2] = m.packed_normal_z[2] = -32768;  // unknown: fine
  EXPECT_EQ(validate(m), "");
  m = makeGridCloud();
  m.height = 1;
  m.width = m.num_points;
  m.grid_step = 0;
  EXPECT_NE(validate(m).find("organized"), std::string::npos);
  m = makeGridCloud();
  m.num_xy = m.num_points;
  m.x.assign(48, 0.0f);
  m.y.assign(48, 0.0f);
  EXPECT_NE(validate(m), "");
  m = makeGridCloud();
  m.z[7] = std::numeric_limits<float>::infinity();
  EXPECT_NE(validate(m).find("infinite"), std::string::npos);
}

TEST(Validation, SegmentsWrongSizesAndUnknownEnums) {
  segment_list_t m = makeSegments();
  m.segments[0].bbox_x = m.frame_width - 1;  // box now runs off the frame
  EXPECT_NE(validate(m).find("outside"), std::string::npos);
  m = makeSegments();
  m.label_encoding = 5;
  EXPECT_NE(validate(m).find("unknown label encoding"), std::string::npos);
  m = makeSegments();
  m.segment_mode = 3;
  EXPECT_NE(validate(m).find("unknown segment mode"), std::string::npos);
  m = makeSegments();
  m.segments[1].id = m.segments[0].id;
  EXPECT_NE(validate(m).find("twice"), std::string::npos);
  m = makeSegments();
  m.segments[0].radius = std::nanf("");
  EXPECT_NE(validate(m), "");
  m = makeSegments();
  m.label_width = 3;
  EXPECT_NE(validate(m), "");
}

TEST(Validation, DetectionsWrongSizesAndUnknownEnums) {
  detection_list_t m = makeDetections();
  m.best = m.num_detections;
  EXPECT_NE(validate(m).find("best index"), std::string::npos);
  m = makeDetections();
  m.detections[0].method = 42;
  EXPECT_NE(validate(m).find("unknown method"), std::string::npos);
  m = makeDetections();
  m.detections[0].score = std::nanf("");
  EXPECT_NE(validate(m), "");
  m = makeDetections();
  m.detections[0].box_width = 0;
  EXPECT_NE(validate(m), "");
}

TEST(Validation, StatusUnknownStateAndNegativeCounters) {
  status_t m = makeStatus();
  m.state = 11;
  EXPECT_NE(validate(m).find("unknown module state"), std::string::npos);
  m = makeStatus();
  m.dropped = -1;
  EXPECT_NE(validate(m), "");
  m = makeStatus();
  m.module = "";
  EXPECT_NE(validate(m), "");
}

// Text fields must be well-formed UTF-8: the monitor writes them into JSON and
// terminals. Each bad string is a different defect (stray byte, overlong form,
// UTF-16 surrogate, cut sequence, beyond U+10FFFF); multi-byte text passes.
TEST(Validation, TextThatIsNotUtf8IsRejected) {
  for (const char* bad : {"\xff", "mod\xc0\xaf", "\xed\xa0\x80", "cut\xe2\x82", "\xf4\x90\x80\x80"}) {
    status_t m = makeStatus();
    m.module = bad;
    EXPECT_NE(validate(m).find("not UTF-8"), std::string::npos) << "module " << testing::PrintToString(bad);
    m = makeStatus();
    m.last_error = bad;
    EXPECT_NE(validate(m).find("not UTF-8"), std::string::npos) << "last_error " << testing::PrintToString(bad);
    frame_t f = makeFrame(8, 6, false);
    f.source = bad;
    EXPECT_NE(validate(f).find("not UTF-8"), std::string::npos) << "source " << testing::PrintToString(bad);
  }
  status_t m = makeStatus();
  m.module = "cloud-filter";
  m.host = "K\xc3\xbc" "che-\xe6\x97\xa5-\xf0\x9f\x98\x80";  // Küche-日-😀 (split: \x is greedy)
  EXPECT_EQ(validate(m), "");
}

TEST(Validation, RandomBytesNeverCrashTheDecoders) {
  std::mt19937 rng(7);
  int rejected = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    // Random payloads behind each real fingerprint reach the field decoders.
    std::vector<uint8_t> buf(8 + rng() % 200);
    for (auto& b : buf) b = static_cast<uint8_t>(rng());
    const int64_t hashes[] = {frame_t::getHash(),   point_cloud_t::getHash(), segment_list_t::getHash(),
                              detection_list_t::getHash(), status_t::getHash(), segment_evidence_list_t::getHash()};
    const int64_t h = hashes[trial % 6];
    for (int i = 0; i < 8; ++i) buf[i] = static_cast<uint8_t>(static_cast<uint64_t>(h) >> (56 - 8 * i));
    std::string r;
    switch (trial % 6) {
      case 0: r = decodeReason<frame_t>(buf); break;
      case 1: r = decodeReason<point_cloud_t>(buf); break;
      case 2: r = decodeReason<segment_list_t>(buf); break;
      case 3: r = decodeReason<detection_list_t>(buf); break;
      case 4: r = decodeReason<segment_evidence_list_t>(buf); break;
      default: r = decodeReason<status_t>(buf); break;
    }
    rejected += !r.empty();
  }
  EXPECT_EQ(rejected, 2000);
}
