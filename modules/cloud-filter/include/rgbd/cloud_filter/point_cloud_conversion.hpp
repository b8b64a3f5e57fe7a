#pragma once
// rgbd::point_cloud_t (structure of arrays) <-> FilteredCloud (PCL points).
#include "rgbd/cloud_filter/cloud_filter.hpp"

namespace rgbd {

struct point_cloud_t;

/// The message of a filtered cloud (normals included when the cloud has any finite one).
point_cloud_t toMessage(const FilteredCloud& cloud);

/// The cloud of a validated message; throws std::invalid_argument naming what
/// is inconsistent (array sizes, grid) so a node can reject the message.
FilteredCloud fromMessage(const point_cloud_t& msg);

}  // namespace rgbd
