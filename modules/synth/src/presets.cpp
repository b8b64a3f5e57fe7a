// The preset suite: 13 sequences mirroring the conditions ARL-TN-0474 names
// for its recorded office sequences (section 4-5): distance, dark bag on a
// dark background, shadow, occlusion by an umbrella or a desk leg, bags
// touching a cubicle wall or desk drawers, multi-coloured bags, and plain
// well-lit bags on the floor, a desk and a chair; plus one without a bag.
#include <map>
#include <stdexcept>

#include "rgbd/synth/generator.hpp"

namespace rgbd::synth {
namespace {

using V2 = Eigen::Vector2f;
using V3 = Eigen::Vector3f;

SequenceSpec base(const std::string& name, const std::string& description) {
  SequenceSpec s;
  s.name = name;
  s.description = description;
  return s;
}

CameraPath handHeld(V3 start, V3 end, V3 look_start, V3 look_end) {
  CameraPath c;
  c.rig = CameraRig::kHandHeld;
  c.start = start;
  c.end = end;
  c.look_start = look_start;
  c.look_end = look_end;
  return c;
}

CameraPath robot(V3 start, V3 end, V3 look_start, V3 look_end) {
  CameraPath c = handHeld(start, end, look_start, look_end);
  c.rig = CameraRig::kRobot;
  c.jitter_m = 0;
  c.jitter_deg = 0;
  return c;
}

BagSpec floorBag(float x, float z, float yaw = 0) {
  BagSpec b;
  b.support = BagSupport::kFloor;
  b.offset = V2(x, z);
  b.yaw_deg = yaw;
  return b;
}

// A row of cubicles along one side: partitions perpendicular and parallel to the aisle.
void cubicleRow(SequenceSpec& s, float x_aisle, float x_wall, float z0, float z1, const V3& fabric) {
  for (float z = z0; z <= z1 + 1e-3f; z += 2.4f) {
    PartitionSpec p;
    p.a = V2(x_aisle, z);
    p.b = V2(x_wall, z);
    p.fabric = fabric;
    s.partitions.push_back(p);
  }
}

// One function per preset; the table names them in suite order.
SequenceSpec seg01Far() {
  SequenceSpec s = base("seg01-far", "bag standing on the floor 6.3-7.4 m away down a corridor of cubicles (hand-held)");
  s.room_min = V3(-2.4f, 0, -1);
  s.room_max = V3(2.4f, 2.7f, 11);
  cubicleRow(s, -0.9f, -2.4f, 1.5f, 8.7f, V3(0.16f, 0.2f, 0.26f));
  cubicleRow(s, 0.9f, 2.4f, 1.5f, 8.7f, V3(0.16f, 0.2f, 0.26f));
  s.desks.push_back({V2(-1.65f, 3.9f), 90, 1.4f, 0.7f, 0.74f, true, true, V3(0.45f, 0.3f, 0.16f)});
  s.desks.push_back({V2(1.65f, 6.3f), -90, 1.4f, 0.7f, 0.74f, true, true, V3(0.45f, 0.3f, 0.16f)});
  s.shelves.push_back({V2(-1.2f, 10.8f), 0, 1.0f, 1.8f});
  s.bags.push_back(floorBag(0.25f, 7.5f, 10));
  s.bags[0].body = V3(0.35f, 0.05f, 0.04f);
  s.posters = 5;
  s.clutter = 6;
  s.camera = handHeld(V3(-0.1f, 1.45f, 0.1f), V3(0.15f, 1.4f, 1.2f), V3(0.1f, 0.5f, 7.5f), V3(0.4f, 0.4f, 7.5f));
  return s;
}

SequenceSpec seg02Dark() {
  SequenceSpec s = base("seg02-dark", "black bag on dark carpet against a dark cubicle wall, dim light (hand-held)");
  s.floor_colour = V3(0.03f, 0.03f, 0.035f);
  s.wall_colour = V3(0.25f, 0.24f, 0.22f);
  PartitionSpec p;
  p.a = V2(-1.8f, 3.3f);
  p.b = V2(1.9f, 3.3f);
  p.fabric = V3(0.035f, 0.035f, 0.04f);
  s.partitions.push_back(p);
  s.chairs.push_back({V2(-0.9f, 2.6f), 20, V3(0.03f, 0.03f, 0.035f)});
  BagSpec b = floorBag(0.2f, 3.04f, -5);
  b.body = V3(0.02f, 0.02f, 0.025f);
  b.accent = V3(0.012f, 0.012f, 0.014f);
  b.straps = V3(0.01f, 0.01f, 0.01f);
  b.fullness = 0.7f;
  s.bags.push_back(b);
  s.lighting.ambient = 0.12f;
  s.lighting.sun = 0.3f;
  s.lighting.lamp = 0.2f;
  s.camera = handHeld(V3(-0.4f, 1.3f, 0.4f), V3(0.4f, 1.35f, 1.0f), V3(0.2f, 0.3f, 3.0f), V3(0.2f, 0.3f, 3.0f));
  return s;
}

SequenceSpec seg03Shadow() {
  SequenceSpec s = base("seg03-shadow", "bag on the floor under a desk, in the desk's cast shadow (robot)");
  s.desks.push_back({V2(0.2f, 3.3f), 0, 1.6f, 0.75f, 0.74f, false, true, V3(0.5f, 0.34f, 0.18f)});
  s.chairs.push_back({V2(-0.9f, 2.7f), 30, V3(0.1f, 0.1f, 0.12f)});
  s.bags.push_back(floorBag(0.25f, 3.25f, 0));
  s.bags[0].body = V3(0.1f, 0.25f, 0.08f);
  s.lighting.ambient = 0.1f;
  s.lighting.sun = 1.4f;
  s.lighting.sun_dir = V3(0.1f, -1.0f, 0.15f);
  s.lighting.lamp = 0.12f;
  s.posters = 3;
  s.camera = robot(V3(-0.4f, 0.55f, 0.3f), V3(0.4f, 0.55f, 1.3f), V3(0.15f, 0.3f, 3.3f), V3(0.2f, 0.3f, 3.3f));
  return s;
}

SequenceSpec seg04Umbrella() {
  SequenceSpec s = base("seg04-umbrella", "bag on the floor partly hidden behind an open umbrella (hand-held)");
  s.umbrellas.push_back({V2(-0.42f, 2.45f), 0.48f, 25, 50, V3(0.02f, 0.02f, 0.05f)});
  s.shelves.push_back({V2(-1.6f, 7.8f), 0, 1.2f, 1.8f});
  s.desks.push_back({V2(1.4f, 3.6f), -20, 1.4f, 0.7f, 0.74f, true, true, V3(0.45f, 0.3f, 0.16f)});
  BagSpec b = floorBag(-0.05f, 3.0f, 10);
  b.body = V3(0.05f, 0.2f, 0.08f);
  s.bags.push_back(b);
  s.camera = handHeld(V3(-0.05f, 1.2f, 0.3f), V3(0.6f, 1.25f, 0.9f), V3(-0.1f, 0.3f, 3.0f), V3(0.0f, 0.3f, 3.0f));
  return s;
}

SequenceSpec seg05DeskLeg() {
  SequenceSpec s = base("seg05-desk-leg", "bag behind a desk's legs and modesty panel, seen from a low robot (robot)");
  s.desks.push_back({V2(0.1f, 2.3f), 0, 1.6f, 0.7f, 0.74f, false, true, V3(0.45f, 0.3f, 0.16f)});
  s.chairs.push_back({V2(-0.5f, 1.7f), -15, V3(0.05f, 0.05f, 0.06f)});
  BagSpec b = floorBag(0.35f, 2.95f, -10);
  b.body = V3(0.03f, 0.06f, 0.25f);
  s.bags.push_back(b);
  s.posters = 3;
  s.camera = robot(V3(-0.6f, 0.4f, 0.3f), V3(0.6f, 0.4f, 0.7f), V3(0.3f, 0.25f, 2.95f), V3(0.35f, 0.25f, 2.95f));
  return s;
}

SequenceSpec seg06Cubicle() {
  SequenceSpec s = base("seg06-cubicle", "bag leaning on a cubicle wall of nearly the same colour (hand-held)");
  PartitionSpec back;
  back.a = V2(-1.6f, 3.3f);
  back.b = V2(1.6f, 3.3f);
  s.partitions.push_back(back);
  PartitionSpec side;
  side.a = V2(1.6f, 3.3f);
  side.b = V2(1.6f, 1.6f);
  s.partitions.push_back(side);
  s.desks.push_back({V2(-0.7f, 2.9f), 0, 1.4f, 0.7f, 0.74f, true, true, V3(0.45f, 0.3f, 0.16f)});
  BagSpec b = floorBag(0.65f, 3.04f, 0);
  b.pose = BagPose::kLeaning;
  b.body = V3(0.13f, 0.17f, 0.24f);
  b.accent = V3(0.1f, 0.13f, 0.2f);
  b.straps = V3(0.05f, 0.06f, 0.08f);
  s.bags.push_back(b);
  s.camera = handHeld(V3(0.0f, 1.4f, 0.3f), V3(0.6f, 1.35f, 1.0f), V3(0.5f, 0.3f, 3.1f), V3(0.6f, 0.3f, 3.1f));
  return s;
}

SequenceSpec seg07Drawers() {
  SequenceSpec s = base("seg07-drawers", "grey bag standing against grey desk drawers (robot)");
  s.desks.push_back({V2(0.0f, 3.4f), 0, 1.5f, 0.75f, 0.74f, true, true, V3(0.45f, 0.3f, 0.16f)});
  BagSpec b = floorBag(0.53f, 2.87f, 0);
  b.body = V3(0.22f, 0.22f, 0.24f);
  b.accent = V3(0.1f, 0.1f, 0.11f);
  b.fullness = 0.8f;
  s.bags.push_back(b);
  s.chairs.push_back({V2(-0.3f, 2.7f), 10, V3(0.05f, 0.05f, 0.06f)});
  s.camera = robot(V3(-0.3f, 0.5f, 0.4f), V3(0.6f, 0.5f, 1.2f), V3(0.4f, 0.3f, 3.0f), V3(0.5f, 0.3f, 3.0f));
  return s;
}

SequenceSpec seg08Multicolor() {
  SequenceSpec s = base("seg08-multicolor", "two multi-coloured bags, one standing, one lying (hand-held)");
  BagSpec a = floorBag(-0.55f, 3.0f, 20);
  a.body = V3(0.6f, 0.04f, 0.03f);
  a.accent = V3(0.75f, 0.5f, 0.02f);
  a.straps = V3(0.02f, 0.02f, 0.02f);
  BagSpec b = floorBag(0.6f, 2.6f, -35);
  b.pose = BagPose::kLying;
  b.body = V3(0.02f, 0.3f, 0.3f);
  b.accent = V3(0.8f, 0.22f, 0.02f);
  b.straps = V3(0.3f, 0.3f, 0.3f);
  b.fullness = 0.6f;
  s.bags = {a, b};
  s.desks.push_back({V2(0.0f, 4.2f), 0, 1.6f, 0.7f, 0.74f, true, true, V3(0.45f, 0.3f, 0.16f)});
  s.camera = handHeld(V3(-0.3f, 1.4f, 0.3f), V3(0.3f, 1.45f, 1.0f), V3(0.0f, 0.2f, 2.8f), V3(0.05f, 0.2f, 2.8f));
  return s;
}

SequenceSpec seg09Floor() {
  SequenceSpec s = base("seg09-floor", "well-lit red bag on open carpet, approached from 3.3 to 1.6 m (hand-held; easy)");
  BagSpec b = floorBag(0.0f, 3.2f, -10);
  b.body = V3(0.5f, 0.08f, 0.05f);
  s.bags.push_back(b);
  s.clutter = 4;
  s.lighting.ambient = 0.35f;
  s.camera = handHeld(V3(0.0f, 1.3f, 0.0f), V3(0.15f, 1.25f, 1.5f), V3(0.0f, 0.25f, 3.2f), V3(0.0f, 0.25f, 3.2f));
  return s;
}

SequenceSpec seg10Desk() {
  SequenceSpec s = base("seg10-desk", "bag lying on a desk beside a monitor and a mug (hand-held)");
  s.desks.push_back({V2(0.2f, 2.4f), 0, 1.5f, 0.75f, 0.74f, true, true, V3(0.5f, 0.35f, 0.18f)});
  s.chairs.push_back({V2(0.0f, 1.7f), 170, V3(0.05f, 0.05f, 0.06f)});
  BagSpec b;
  b.support = BagSupport::kDesk;
  b.offset = V2(0.42f, -0.05f);
  b.yaw_deg = 75;
  b.pose = BagPose::kLying;
  b.fullness = 0.6f;
  b.body = V3(0.08f, 0.08f, 0.3f);
  s.bags.push_back(b);
  s.camera = handHeld(V3(-0.3f, 1.5f, 0.2f), V3(0.4f, 1.5f, 0.8f), V3(0.6f, 0.8f, 2.4f), V3(0.6f, 0.8f, 2.4f));
  return s;
}

SequenceSpec seg11Chair() {
  SequenceSpec s = base("seg11-chair", "bag standing on an office chair in front of a desk (robot)");
  s.desks.push_back({V2(0.0f, 3.3f), 0, 1.5f, 0.75f, 0.74f, true, true, V3(0.45f, 0.3f, 0.16f)});
  s.chairs.push_back({V2(0.0f, 2.6f), 0, V3(0.05f, 0.05f, 0.06f)});
  BagSpec b;
  b.support = BagSupport::kChair;
  b.offset = V2(0.0f, -0.03f);
  b.fullness = 0.75f;
  b.body = V3(0.35f, 0.2f, 0.05f);
  s.bags.push_back(b);
  s.camera = robot(V3(-0.4f, 0.6f, 0.5f), V3(0.3f, 0.6f, 1.3f), V3(0.0f, 0.65f, 2.6f), V3(0.0f, 0.65f, 2.6f));
  return s;
}

SequenceSpec seg12WallSlack() {
  SequenceSpec s = base("seg12-wall-slack", "nearly empty, slack bag leaning on the wall beside a full bookshelf (robot)");
  s.room_max = V3(3, 2.7f, 5.0f);
  s.shelves.push_back({V2(-0.75f, 4.85f), 0, 1.0f, 1.8f});
  BagSpec b = floorBag(0.45f, 4.77f, 0);
  b.pose = BagPose::kLeaning;
  b.fullness = 0.1f;
  b.body = V3(0.25f, 0.18f, 0.1f);
  b.accent = V3(0.1f, 0.07f, 0.04f);
  s.bags.push_back(b);
  s.posters = 3;
  s.camera = robot(V3(-0.5f, 0.5f, 1.0f), V3(0.3f, 0.5f, 2.6f), V3(0.2f, 0.4f, 4.8f), V3(0.4f, 0.4f, 4.8f));
  return s;
}

SequenceSpec seg13Empty() {
  SequenceSpec s = base("seg13-empty", "cluttered office with no bag: every detection is a false positive (hand-held)");
  s.desks.push_back({V2(-1.2f, 3.0f), 10, 1.4f, 0.7f, 0.74f, true, true, V3(0.45f, 0.3f, 0.16f)});
  s.desks.push_back({V2(1.3f, 4.0f), -15, 1.4f, 0.7f, 0.74f, true, true, V3(0.4f, 0.28f, 0.15f)});
  s.chairs.push_back({V2(-1.0f, 2.3f), 160, V3(0.05f, 0.05f, 0.06f)});
  s.chairs.push_back({V2(0.8f, 3.2f), 200, V3(0.2f, 0.05f, 0.05f)});
  s.shelves.push_back({V2(0.0f, 7.8f), 0, 1.2f, 1.8f});
  s.umbrellas.push_back({V2(0.6f, 2.4f), 0.45f, 35, -60, V3(0.3f, 0.02f, 0.02f)});
  cubicleRow(s, -0.6f, -3.0f, 5.0f, 5.0f, V3(0.16f, 0.2f, 0.26f));
  s.clutter = 16;
  s.posters = 5;
  s.camera = handHeld(V3(-0.3f, 1.4f, 0.2f), V3(0.5f, 1.4f, 1.0f), V3(-0.5f, 0.5f, 4.0f), V3(0.6f, 0.5f, 4.0f));
  return s;
}

const std::map<std::string, SequenceSpec (*)()>& table() {
  static const std::map<std::string, SequenceSpec (*)()> t = {
      {"seg01-far", seg01Far},
      {"seg02-dark", seg02Dark},
      {"seg03-shadow", seg03Shadow},
      {"seg04-umbrella", seg04Umbrella},
      {"seg05-desk-leg", seg05DeskLeg},
      {"seg06-cubicle", seg06Cubicle},
      {"seg07-drawers", seg07Drawers},
      {"seg08-multicolor", seg08Multicolor},
      {"seg09-floor", seg09Floor},
      {"seg10-desk", seg10Desk},
      {"seg11-chair", seg11Chair},
      {"seg12-wall-slack", seg12WallSlack},
      {"seg13-empty", seg13Empty},
  };
  return t;
}

}  // namespace

std::vector<std::string> presetNames() {
  std::vector<std::string> names;
  for (const auto& kv : table()) names.push_back(kv.first);
  return names;  // std::map keeps them in suite order (seg01 ... seg13)
}

SequenceSpec preset(const std::string& name) {
  const auto it = table().find(name);
  if (it == table().end()) {
    std::string all;
    for (const auto& n : presetNames()) all += (all.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown preset '" + name + "' (known: " + all + ")");
  }
  return it->second();
}

}  // namespace rgbd::synth
