#pragma once
// rgbd_synth: a virtual Kinect in a procedural office. Generates RGB-D
// sequences with backpacks and their ground-truth boxes, mirroring the
// conditions of ARL-TN-0474's 13 recorded sequences (distance, dark bag on a
// dark background, shadow, occlusion, bags touching walls or drawers,
// multi-coloured bags), deterministically from a seed.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "rgbd/frame_codec.hpp"
#include "rgbd/synth/kinect_noise.hpp"

namespace rgbd::synth {

struct LabelBox {
  cv::Rect box;       ///< axis-aligned box of the object's visible pixels (colour image)
  std::string label;  ///< "backpack"
};

struct SynthFrame {
  rgbd::RgbdFrame frame;         ///< colour RGB CV_8UC3, depth CV_16UC1 mm (after noise)
  std::vector<LabelBox> labels;  ///< one per bag with >= min_visible_pixels visible pixels
  cv::Mat bag_ids;               ///< CV_8UC1 on the colour grid: k = pixel of bag k (1-based), 0 = none
  cv::Mat true_depth;            ///< CV_32FC1 ideal depth in metres before noise (0 = none)
};

/// Where a bag rests. Positions are world metres: x right, y up (floor y = 0), z forward.
enum class BagSupport { kFloor, kDesk, kChair };
enum class BagPose { kStanding, kLying, kLeaning };

struct BagSpec {
  BagSupport support = BagSupport::kFloor;
  int support_index = 0;             ///< which desk / chair (for kDesk / kChair)
  Eigen::Vector2f offset{0, 0};      ///< floor: world (x, z); desk/chair: offset from its centre
  float yaw_deg = 0;                 ///< rotation about the vertical; 0 = front faces -z (the camera)
  BagPose pose = BagPose::kStanding;
  float fullness = 1.0f;             ///< 1 = full and bulging, 0 = slack and sagging
  float scale = 1.0f;                ///< 1 = 0.32 x 0.44 x 0.2 m school backpack
  Eigen::Vector3f body{0.55f, 0.08f, 0.07f};    ///< linear RGB albedo of the body
  Eigen::Vector3f accent{0.05f, 0.05f, 0.06f};  ///< pocket, flap and bottom
  Eigen::Vector3f straps{0.03f, 0.03f, 0.03f};
  bool use_photo = false;            ///< map SequenceSpec::photo on the front (when given)
};

struct DeskSpec {
  Eigen::Vector2f centre{0, 3};  ///< world (x, z) of the top's centre
  float yaw_deg = 0;
  float width = 1.4f, depth = 0.7f, height = 0.74f;
  bool drawers = true;   ///< a drawer pedestal on the right
  bool monitor = true;
  Eigen::Vector3f top{0.45f, 0.30f, 0.16f};  ///< linear RGB
};

struct PartitionSpec {  ///< a cubicle wall panel
  Eigen::Vector2f a{-1, 4}, b{1, 4};  ///< world (x, z) of its ends
  float height = 1.5f;
  Eigen::Vector3f fabric{0.16f, 0.20f, 0.26f};
};

struct ChairSpec {
  Eigen::Vector2f centre{0, 2.5f};
  float yaw_deg = 0;  ///< 0 = the back is on the far side (+z) of the seat
  Eigen::Vector3f colour{0.03f, 0.03f, 0.035f};
};

struct ShelfSpec {  ///< a bookshelf against a wall, full of books (strong gradients)
  Eigen::Vector2f centre{0, 6};
  float yaw_deg = 0;
  float width = 1.0f, height = 1.8f;
};

struct UmbrellaSpec {  ///< an open umbrella left on the floor to dry
  Eigen::Vector2f centre{0, 2};
  float radius = 0.5f;
  float tilt_deg = 30;  ///< tilt of the canopy towards the camera
  float yaw_deg = 0;
  Eigen::Vector3f colour{0.02f, 0.02f, 0.025f};
};

enum class CameraRig { kHandHeld, kRobot };

struct CameraPath {
  CameraRig rig = CameraRig::kHandHeld;
  Eigen::Vector3f start{0, 1.4f, 0.3f}, end{0.5f, 1.4f, 0.8f};  ///< eye positions, world metres
  Eigen::Vector3f look_start{0, 0.3f, 3}, look_end{0, 0.3f, 3};  ///< look-at points
  float jitter_m = 0.01f;     ///< hand-held position tremor amplitude
  float jitter_deg = 0.8f;    ///< hand-held rotation tremor amplitude
};

struct Lighting {
  float ambient = 0.25f;                      ///< uniform sky/bounce light
  float sun = 0.9f;                           ///< directional light (shadowed)
  Eigen::Vector3f sun_dir{0.3f, -1.0f, 0.25f};  ///< direction the light travels
  float lamp = 0.5f;                          ///< point light near the camera (no shadow)
  float exposure = 1.0f;
};

struct SequenceSpec {
  std::string name;
  std::string description;
  int frames = 30;
  double frame_rate = 30.0;
  int64_t start_utime = 1300000000000000;  ///< first frame's timestamp, microseconds
  Eigen::Vector3f room_min{-3, 0, -1}, room_max{3, 2.7f, 8};  ///< the room's interior box
  Eigen::Vector3f floor_colour{0.12f, 0.13f, 0.15f};
  Eigen::Vector3f wall_colour{0.62f, 0.60f, 0.55f};
  std::vector<BagSpec> bags;
  std::vector<DeskSpec> desks;
  std::vector<PartitionSpec> partitions;
  std::vector<ChairSpec> chairs;
  std::vector<ShelfSpec> shelves;
  std::vector<UmbrellaSpec> umbrellas;
  int clutter = 12;        ///< random boxes, mugs, bins, papers on desks and floor
  int posters = 2;         ///< framed pictures on the walls
  CameraPath camera;
  Lighting lighting;
  KinectNoiseSpec noise;
  int min_visible_pixels = 150;  ///< bags with fewer visible pixels get no label
  cv::Mat photo;           ///< optional RGB photo for bags with use_photo (e.g. --texture)
  rgbd::CameraModel camera_model;  ///< 640x480, fx=fy=525, cx=319.5, cy=239.5
};

/// The names of the preset suite: seg01-far ... seg13-empty.
std::vector<std::string> presetNames();
/// One preset; throws std::invalid_argument naming the valid names when unknown.
SequenceSpec preset(const std::string& name);

class Scene;  // the built geometry (internal)

/// Builds the scene of a spec once (geometry, textures) and renders any frame
/// on demand. render() is const and depends only on (spec, seed, index).
class SequenceGenerator {
 public:
  SequenceGenerator(const SequenceSpec& spec, uint64_t seed);
  ~SequenceGenerator();
  SequenceGenerator(SequenceGenerator&&) noexcept;
  SequenceGenerator& operator=(SequenceGenerator&&) noexcept;

  int size() const;
  SynthFrame render(int index) const;
  const SequenceSpec& spec() const { return spec_; }

 private:
  SequenceSpec spec_;
  uint64_t seed_;
  std::unique_ptr<Scene> scene_;
};

}  // namespace rgbd::synth
