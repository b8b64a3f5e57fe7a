#include "rgbd/cloud_filter/point_cloud_conversion.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "rgbd/point_cloud_t.hpp"

namespace rgbd {

point_cloud_t toMessage(const FilteredCloud& in) {
  point_cloud_t m;
  m.utime = in.utime;
  m.seq = in.seq;
  m.frame_width = in.frame_width;
  m.frame_height = in.frame_height;
  m.camera = in.camera.toMessage();
  m.filter_mode = in.paper_mode ? point_cloud_t::MODE_PAPER : point_cloud_t::MODE_FAST;
  const Cloud& cloud = *in.cloud;
  // The message says "organized" by height > 1; a one-row grid goes as an
  // unorganized cloud of its finite points.
  const bool organized = in.organized() && cloud.height > 1;
  std::vector<int> keep;
  keep.reserve(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const CloudPoint& p = cloud.points[i];
    if (organized || (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) keep.push_back(static_cast<int>(i));
  }
  m.num_points = static_cast<int32_t>(keep.size());
  m.width = organized ? static_cast<int32_t>(cloud.width) : m.num_points;
  m.height = organized ? static_cast<int32_t>(cloud.height) : 1;
  m.grid_step = organized ? in.grid_step : 0;
  bool any_normal = false;
  for (int i : keep) any_normal = any_normal || std::isfinite(cloud.points[i].normal_x);
  m.num_normals = any_normal ? m.num_points : 0;
  m.x.resize(m.num_points);
  m.y.resize(m.num_points);
  m.z.resize(m.num_points);
  m.rgb.resize(m.num_points);
  m.normal_x.resize(m.num_normals);
  m.normal_y.resize(m.num_normals);
  m.normal_z.resize(m.num_normals);
  for (int j = 0; j < m.num_points; ++j) {
    const CloudPoint& p = cloud.points[keep[j]];
    m.x[j] = p.x;
    m.y[j] = p.y;
    m.z[j] = p.z;
    m.rgb[j] = static_cast<int32_t>(p.rgba & 0x00FFFFFFu);
    if (any_normal) {
      m.normal_x[j] = p.normal_x;
      m.normal_y[j] = p.normal_y;
      m.normal_z[j] = p.normal_z;
    }
  }
  return m;
}

FilteredCloud fromMessage(const point_cloud_t& m) {
  if (m.num_points < 0 || static_cast<size_t>(m.num_points) != m.x.size() || m.x.size() != m.y.size() ||
      m.x.size() != m.z.size() || m.x.size() != m.rgb.size())
    throw std::invalid_argument("point_cloud_t arrays disagree with num_points");
  if (static_cast<long long>(m.width) * m.height != m.num_points)
    throw std::invalid_argument("point_cloud_t width*height != num_points");
  if (m.num_normals != 0 && (m.num_normals != m.num_points || m.normal_x.size() != m.x.size() ||
                             m.normal_y.size() != m.x.size() || m.normal_z.size() != m.x.size()))
    throw std::invalid_argument("point_cloud_t normals disagree with num_points");
  FilteredCloud out;
  out.utime = m.utime;
  out.seq = m.seq;
  out.frame_width = m.frame_width;
  out.frame_height = m.frame_height;
  out.camera = CameraModel::fromMessage(m.camera, m.frame_width, m.frame_height);
  out.paper_mode = m.filter_mode == point_cloud_t::MODE_PAPER;
  out.grid_step = m.height > 1 ? m.grid_step : 0;
  Cloud& cloud = *out.cloud;
  cloud.width = m.width;
  cloud.height = m.height;
  cloud.is_dense = !out.organized();
  cloud.points.resize(m.num_points);
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < m.num_points; ++i) {
    CloudPoint& p = cloud.points[i];
    p.x = m.x[i];
    p.y = m.y[i];
    p.z = m.z[i];
    p.rgba = static_cast<uint32_t>(m.rgb[i]) & 0x00FFFFFFu;
    if (m.num_normals) {
      p.normal_x = m.normal_x[i];
      p.normal_y = m.normal_y[i];
      p.normal_z = m.normal_z[i];
    } else {
      p.normal_x = p.normal_y = p.normal_z = kNaN;
    }
    p.curvature = 0;
  }
  return out;
}

}  // namespace rgbd
