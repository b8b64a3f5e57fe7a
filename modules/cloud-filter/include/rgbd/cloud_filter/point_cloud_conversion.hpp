#pragma once
// rgbd::point_cloud_t (structure of arrays) <-> FilteredCloud (PCL points).
#include "rgbd/cloud_filter/cloud_filter.hpp"

namespace rgbd {

struct point_cloud_t;

/// How toMessage stores the points (point_cloud_t::ENCODING_*).
enum class CloudEncoding {
  kFloat,  ///< x, y, z and normals as floats: any cloud, 28 bytes a point
  kGrid,   ///< organized clouds: z + colour + int16 normals, 14 bytes a point; x, y
           ///< are recomputed exactly by fromMessage. Unorganized clouds still go as kFloat.
};

/// The message of a filtered cloud (normals included when the cloud has any finite one).
point_cloud_t toMessage(const FilteredCloud& cloud, CloudEncoding encoding = CloudEncoding::kGrid);
/// The same into `out`, reusing its arrays' memory (a node calls it once per frame).
void toMessage(const FilteredCloud& cloud, point_cloud_t& out, CloudEncoding encoding = CloudEncoding::kGrid);

/// The cloud of a validated message; throws std::invalid_argument naming what
/// is inconsistent (array sizes, grid) so a node can reject the message.
FilteredCloud fromMessage(const point_cloud_t& msg);
/// The same into `out`, reusing its points' memory when `out.cloud` is not shared.
void fromMessage(const point_cloud_t& msg, FilteredCloud& out);

/// int16 normal component <-> float (the ENCODING_GRID packing; -32768 = unknown = NaN).
int16_t packNormal(float v);
float unpackNormal(int16_t v);

}  // namespace rgbd
