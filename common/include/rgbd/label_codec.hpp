#pragma once
// The label image of a segment list: CV_16UC1, value k = segment id k, 0 = none.
#include <opencv2/core.hpp>

namespace rgbd {

class segment_list_t;

/// Fills label_width/height/step/encoding/size/data of `msg` from `labels`
/// (whose grid is the frame's subsampled by `step`). zlib_level < 0 stores raw.
void encodeLabels(const cv::Mat& labels, int step, int zlib_level, segment_list_t& msg);

/// The label image of a validated message; throws CodecError when it does not
/// decode or holds a value that is not one of the message's segment ids.
cv::Mat decodeLabels(const segment_list_t& msg);

}  // namespace rgbd
