// Builds the office of a SequenceSpec: furniture from the spec, clutter and
// posters from the seed, backpacks (bag_mesh.cpp's parts) with their textures and pose.
#include <algorithm>
#include <cmath>

#include "random.hpp"
#include "scene.hpp"

namespace rgbd::synth {
namespace {

Vec3 colour(double r, double g, double b) { return Vec3(static_cast<float>(r), static_cast<float>(g), static_cast<float>(b)); }

struct Rect2 {  ///< an oriented footprint on the floor
  Vec2 c;
  Vec2 half;
  float yaw_deg;
  bool contains(const Vec2& p, float margin) const {
    const float a = yaw_deg * static_cast<float>(M_PI) / 180;
    // yawMatrix maps local x to (cos a, -sin a) in (x, z).
    const Vec2 d = p - c;
    const float lx = d.x() * std::cos(a) - d.y() * std::sin(a);
    const float lz = d.x() * std::sin(a) + d.y() * std::cos(a);
    return std::fabs(lx) < half.x() + margin && std::fabs(lz) < half.y() + margin;
  }
};

struct Frame2 {  ///< a support surface: its centre, height and yaw
  Vec3 centre;
  float yaw_deg;
  Vec2 half;
};

class Builder {
 public:
  Builder(const SequenceSpec& spec, uint64_t seed) : spec_(spec), rng_(mixSeed(seed, 0x5ce7e)) {
    s_ = std::make_unique<Scene>();
    s_->room_min = spec.room_min;
    s_->room_max = spec.room_max;
  }

  std::unique_ptr<Scene> build() {
    materials();
    for (const DeskSpec& d : spec_.desks) desk(d);
    for (const PartitionSpec& p : spec_.partitions) partition(p);
    for (const ChairSpec& c : spec_.chairs) chair(c);
    for (const ShelfSpec& sh : spec_.shelves) shelf(sh);
    for (const UmbrellaSpec& u : spec_.umbrellas) umbrella(u);
    for (size_t i = 0; i < spec_.bags.size(); ++i) bag(spec_.bags[i], static_cast<int>(i) + 1);
    roomDressing();
    clutter();
    const Vec3 mid = 0.5f * (spec_.room_min + spec_.room_max);
    s_->lamp_pos = Vec3(mid.x(), spec_.room_max.y() - 0.3f, std::min(spec_.camera.start.z() + 2.0f, spec_.room_max.z() - 0.5f));
    s_->buildShadowMap(spec_.lighting.sun_dir, 1024);
    buildFloorLightMap(*s_);
    return std::move(s_);
  }

 private:
  int mat(const Vec3& c, int tex = -1, Vec2 scale = Vec2(1, 1), bool emissive = false) {
    Material m;
    m.colour = c;
    m.texture = tex;
    m.uv_scale = scale;
    m.emissive = emissive;
    return s_->addMaterial(m);
  }

  void add(Mesh m, int material, int bag = 0) {
    m.material = material;
    m.bag = bag;
    m.updateBounds();
    s_->meshes.push_back(std::move(m));
  }

  /// A box with local centre `c` in a frame (yaw about the vertical, then translation).
  void box(const Vec3& c, const Vec3& half, const Mat3& r, const Vec3& t, int material, const Mat3& local = Mat3::Identity()) {
    Mesh m = makeBox(half);
    m.transform(local, Vec3::Zero());
    m.transform(r, r * c + t);  // positions = r * (local * p + c) + t
    add(std::move(m), material);
  }

  void materials() {
    const uint64_t base = rng_.next();
    tex_carpet_ = s_->addTexture(carpetTexture(base + 1));
    tex_plaster_ = s_->addTexture(plasterTexture(base + 2));
    tex_fabric_ = s_->addTexture(fabricTexture(base + 3));
    tex_wood_ = s_->addTexture(woodTexture(base + 4));
    tex_cardboard_ = s_->addTexture(cardboardTexture(base + 5));
    tex_keyboard_ = s_->addTexture(keyboardTexture());
    tex_umbrella_ = s_->addTexture(umbrellaTexture());
    s_->floor_material = mat(spec_.floor_colour, tex_carpet_, Vec2(1 / 0.8f, 1 / 0.8f));
    s_->wall_material = mat(spec_.wall_colour, tex_plaster_, Vec2(1 / 1.5f, 1 / 1.5f));
    s_->ceiling_material = mat(colour(0.7, 0.7, 0.68), s_->addTexture(ceilingTileTexture()), Vec2(1 / 0.6f, 1 / 0.6f));
    metal_ = mat(colour(0.35, 0.36, 0.38));
    dark_metal_ = mat(colour(0.04, 0.04, 0.045));
    alu_ = mat(colour(0.55, 0.56, 0.58));
  }

  void desk(const DeskSpec& d) {
    const Mat3 r = yawMatrix(d.yaw_deg);
    const Vec3 t(d.centre.x(), 0, d.centre.y());
    const float w = d.width, dp = d.depth, h = d.height;
    const int top = mat(d.top, tex_wood_, Vec2(1 / 1.2f, 1 / 0.3f));
    box(Vec3(0, h - 0.015f, 0), Vec3(w / 2, 0.015f, dp / 2), r, t, top);
    const float leg_h = (h - 0.03f) / 2;
    if (d.drawers) {
      const float px = w / 2 - 0.22f;
      const int body = mat(colour(0.30, 0.30, 0.32));
      const int front = mat(colour(0.38, 0.38, 0.40));
      box(Vec3(px, leg_h, 0.02f), Vec3(0.2f, leg_h, dp / 2 - 0.04f), r, t, body);
      // Three drawers with handles: the strong horizontal gradients of office furniture.
      const float hs[3] = {0.16f, 0.16f, 0.34f};
      float ytop = h - 0.04f;
      for (float dh : hs) {
        const float yc = ytop - dh / 2;
        box(Vec3(px, yc, -dp / 2 + 0.05f), Vec3(0.195f, dh / 2 - 0.006f, 0.012f), r, t, front);
        box(Vec3(px, ytop - 0.035f, -dp / 2 + 0.03f), Vec3(0.06f, 0.007f, 0.01f), r, t, alu_);
        ytop -= dh;
      }
    } else {
      for (int sx = -1; sx <= 1; sx += 2)
        box(Vec3(sx * (w / 2 - 0.04f), leg_h, -dp / 2 + 0.04f), Vec3(0.02f, leg_h, 0.02f), r, t, dark_metal_);
      for (int sx = -1; sx <= 1; sx += 2)
        box(Vec3(sx * (w / 2 - 0.04f), leg_h, dp / 2 - 0.04f), Vec3(0.02f, leg_h, 0.02f), r, t, dark_metal_);
    }
    if (d.drawers) {
      box(Vec3(-w / 2 + 0.04f, leg_h, -dp / 2 + 0.04f), Vec3(0.02f, leg_h, 0.02f), r, t, dark_metal_);
      box(Vec3(-w / 2 + 0.04f, leg_h, dp / 2 - 0.04f), Vec3(0.02f, leg_h, 0.02f), r, t, dark_metal_);
    }
    box(Vec3(0, h - 0.25f, dp / 2 - 0.03f), Vec3(w / 2 - 0.06f, 0.2f, 0.008f), r, t, metal_);  // modesty panel
    if (d.monitor) {
      const int bezel = mat(colour(0.02, 0.02, 0.02));
      box(Vec3(-0.1f, h + 0.005f, dp / 2 - 0.2f), Vec3(0.12f, 0.005f, 0.09f), r, t, bezel);
      box(Vec3(-0.1f, h + 0.12f, dp / 2 - 0.17f), Vec3(0.025f, 0.11f, 0.02f), r, t, bezel);
      box(Vec3(-0.1f, h + 0.38f, dp / 2 - 0.2f), Vec3(0.28f, 0.17f, 0.02f), r, t, bezel);
      const int screen = mat(colour(0.6, 0.6, 0.6), s_->addTexture(screenTexture(rng_.next())), Vec2(1 / 0.52f, 1 / 0.3f), true);
      box(Vec3(-0.1f, h + 0.39f, dp / 2 - 0.221f), Vec3(0.26f, 0.15f, 0.002f), r, t, screen);
      box(Vec3(-0.1f, h + 0.012f, -dp / 2 + 0.2f), Vec3(0.22f, 0.012f, 0.07f), r, t,
          mat(colour(0.08, 0.08, 0.09), tex_keyboard_, Vec2(1 / 0.44f, 1 / 0.14f)));
    }
    obstacles_.push_back({d.centre, Vec2(w / 2, dp / 2), d.yaw_deg});
    desks_.push_back({Vec3(d.centre.x(), h, d.centre.y()), d.yaw_deg, Vec2(w / 2, dp / 2)});
  }

  void partition(const PartitionSpec& p) {
    const Vec2 dir = p.b - p.a;
    const float len = dir.norm();
    if (len < 0.05f) return;
    const float yaw = std::atan2(-dir.y(), dir.x()) * 180.0f / static_cast<float>(M_PI);
    const Mat3 r = yawMatrix(yaw);
    const Vec2 c2 = 0.5f * (p.a + p.b);
    const Vec3 t(c2.x(), 0, c2.y());
    const int fabric = mat(p.fabric, tex_fabric_, Vec2(1 / 0.25f, 1 / 0.25f));
    box(Vec3(0, p.height / 2 + 0.02f, 0), Vec3(len / 2, p.height / 2 - 0.02f, 0.03f), r, t, fabric);
    box(Vec3(0, p.height + 0.01f, 0), Vec3(len / 2, 0.015f, 0.035f), r, t, alu_);  // top trim
    box(Vec3(0, 0.02f, 0), Vec3(len / 2, 0.02f, 0.035f), r, t, dark_metal_);      // base rail
    for (int s = -1; s <= 1; s += 2) box(Vec3(s * len / 2, p.height / 2, 0), Vec3(0.025f, p.height / 2, 0.04f), r, t, alu_);
    obstacles_.push_back({c2, Vec2(len / 2, 0.05f), yaw});
  }

  void chair(const ChairSpec& c) {
    const Mat3 r = yawMatrix(c.yaw_deg);
    const Vec3 t(c.centre.x(), 0, c.centre.y());
    const int fabric = mat(c.colour, tex_fabric_, Vec2(1 / 0.2f, 1 / 0.2f));
    box(Vec3(0, 0.46f, 0), Vec3(0.24f, 0.04f, 0.23f), r, t, fabric);
    box(Vec3(0, 0.82f, 0.23f), Vec3(0.22f, 0.25f, 0.03f), r, t, fabric, axisAngle(Vec3(1, 0, 0), -8));
    box(Vec3(0, 0.6f, 0.2f), Vec3(0.02f, 0.12f, 0.015f), r, t, dark_metal_);
    Mesh post = makeCylinder(0.025f, 0.36f, 10, false);
    post.transform(r, r * Vec3(0, 0.07f, 0) + t);
    add(std::move(post), alu_);
    for (int k = 0; k < 5; ++k) {
      const Mat3 rk = r * yawMatrix(72.0f * k);
      box(Vec3(0.15f, 0.06f, 0), Vec3(0.15f, 0.015f, 0.02f), rk, t, dark_metal_);
      box(Vec3(0.28f, 0.025f, 0), Vec3(0.022f, 0.025f, 0.022f), rk, t, dark_metal_);
    }
    obstacles_.push_back({c.centre, Vec2(0.32f, 0.32f), c.yaw_deg});
    chairs_.push_back({Vec3(c.centre.x(), 0.5f, c.centre.y()), c.yaw_deg, Vec2(0.22f, 0.2f)});
  }

  void shelf(const ShelfSpec& sh) {
    const Mat3 r = yawMatrix(sh.yaw_deg);
    const Vec3 t(sh.centre.x(), 0, sh.centre.y());
    const int wood = mat(colour(0.35, 0.24, 0.13), tex_wood_, Vec2(1 / 1.2f, 1 / 0.3f));
    const float w = sh.width, h = sh.height, d = 0.15f;
    for (int s = -1; s <= 1; s += 2) box(Vec3(s * (w / 2 - 0.01f), h / 2, 0), Vec3(0.01f, h / 2, d), r, t, wood);
    box(Vec3(0, h / 2, d - 0.005f), Vec3(w / 2, h / 2, 0.005f), r, t, wood);
    const int levels = 5;
    for (int l = 0; l <= levels; ++l) {
      const float y = 0.05f + l * (h - 0.07f) / levels;
      box(Vec3(0, y, 0), Vec3(w / 2 - 0.02f, 0.01f, d), r, t, wood);
      if (l == levels) break;
      const float room = (h - 0.07f) / levels - 0.04f;
      float x = -w / 2 + 0.03f;
      while (x < w / 2 - 0.06f) {
        const float bw = static_cast<float>(rng_.uniform(0.015, 0.05));
        if (rng_.chance(0.08)) {  // a gap
          x += static_cast<float>(rng_.uniform(0.03, 0.12));
          continue;
        }
        const float bh = std::min(room, static_cast<float>(rng_.uniform(0.16, 0.3)));
        const float bd = static_cast<float>(rng_.uniform(0.1, 0.14));
        const Vec3 col = rng_.chance(0.3) ? colour(rng_.uniform(0.01, 0.06), rng_.uniform(0.01, 0.06), rng_.uniform(0.01, 0.06))
                                          : colour(rng_.uniform(0.02, 0.7), rng_.uniform(0.02, 0.6), rng_.uniform(0.02, 0.6));
        box(Vec3(x + bw / 2, y + 0.01f + bh / 2, d - 0.01f - bd), Vec3(bw / 2 - 0.001f, bh / 2, bd), r, t, mat(col));
        x += bw;
      }
    }
    obstacles_.push_back({sh.centre, Vec2(w / 2, d), sh.yaw_deg});
  }

  void umbrella(const UmbrellaSpec& u) {
    const float open = 48.0f * static_cast<float>(M_PI) / 180;  // half-angle of the canopy
    const float rs = u.radius / std::sin(open);
    Mesh canopy = makeGrid(48, 10, [&](float a, float b) {
      const float phi = 6.2832f * a;
      const float droop = 0.06f * std::fabs(std::sin(4 * phi));  // scalloped rim between ribs
      const float th = b * (open - droop);
      return Vec3(rs * std::sin(th) * std::cos(phi), rs * std::cos(th) - rs, rs * std::sin(th) * std::sin(phi));
    }, true);
    canopy.double_sided = true;
    for (Vec2& q : canopy.uv) q = Vec2(q.x(), q.y());
    Mesh shaft = makeCylinder(0.007f, 0.85f, 8, true);
    shaft.transform(Mat3::Identity(), Vec3(0, -0.78f, 0));
    Mesh handle = makeCylinder(0.018f, 0.12f, 8, true);
    handle.transform(Mat3::Identity(), Vec3(0, -0.9f, 0));
    // The canopy's convex side faces the camera (-z), tilted up by tilt_deg.
    const Mat3 r = yawMatrix(u.yaw_deg) * axisAngle(Vec3(1, 0, 0), -(90.0f - u.tilt_deg));
    std::vector<Mesh*> parts = {&canopy, &shaft, &handle};
    float ymin = 1e9f;
    for (Mesh* m : parts) {
      m->transform(r, Vec3::Zero());
      for (const Vec3& p : m->pos) ymin = std::min(ymin, p.y());
    }
    const Vec3 t(u.centre.x(), -ymin, u.centre.y());
    for (Mesh* m : parts) m->transform(Mat3::Identity(), t);
    add(std::move(canopy), mat(u.colour, tex_umbrella_, Vec2(1, 1)));
    add(std::move(shaft), dark_metal_);
    add(std::move(handle), mat(colour(0.2, 0.1, 0.05)));
    obstacles_.push_back({u.centre, Vec2(u.radius, u.radius), 0});
  }

  void bag(const BagSpec& b, int id) {
    std::vector<BagPart> parts = bagParts(b, rng_.next());
    // Materials in the order the parts come (textures draw from rng_ in this order).
    const int body_mat = mat(Vec3(1, 1, 1), s_->addTexture(backpackTexture(b, spec_.photo, rng_.next())));
    const Vec3 zip = b.accent * 0.5f + Vec3(0.02f, 0.02f, 0.02f);
    const int pocket_mat = mat(Vec3(1, 1, 1), s_->addTexture(pocketTexture(b.accent, zip, rng_.next())));
    const int lid_mat = mat(Vec3(1, 1, 1), s_->addTexture(pocketTexture(b.accent, zip, rng_.next())));
    const int strap_mat = mat(Vec3(1, 1, 1), s_->addTexture(webbingTexture(b.straps)));
    auto materialOf = [&](BagPart::Kind k) {
      switch (k) {
        case BagPart::kBody: return body_mat;
        case BagPart::kPocket: return pocket_mat;
        case BagPart::kLid: return lid_mat;
        case BagPart::kStrap: return strap_mat;
        case BagPart::kBuckle: break;
      }
      return dark_metal_;
    };

    // Pose, yaw, support.
    Mat3 pose = Mat3::Identity();
    if (b.pose == BagPose::kLying) pose = axisAngle(Vec3(1, 0, 0), 90);
    if (b.pose == BagPose::kLeaning) pose = axisAngle(Vec3(1, 0, 0), 14);
    Vec3 base(b.offset.x(), 0, b.offset.y());
    float yaw = b.yaw_deg;
    const std::vector<Frame2>* supports = b.support == BagSupport::kDesk ? &desks_ : b.support == BagSupport::kChair ? &chairs_ : nullptr;
    if (supports) {
      if (b.support_index < 0 || b.support_index >= static_cast<int>(supports->size()))
        throw std::invalid_argument("bag " + std::to_string(id) + " rests on a desk/chair that does not exist");
      const Frame2& f = (*supports)[b.support_index];
      base = f.centre + yawMatrix(f.yaw_deg) * Vec3(b.offset.x(), 0, b.offset.y());
      yaw += f.yaw_deg;
    }
    const Mat3 r = yawMatrix(yaw) * pose;
    float ymin = 1e9f;
    for (BagPart& p : parts) {
      p.mesh.transform(r, Vec3::Zero());
      for (const Vec3& q : p.mesh.pos) ymin = std::min(ymin, q.y());
    }
    const Vec3 t = base - Vec3(0, ymin, 0);
    for (BagPart& p : parts) {
      p.mesh.transform(Mat3::Identity(), t);
      add(std::move(p.mesh), materialOf(p.kind), id);
    }
    s_->bag_count = id;
    keep_clear_.push_back(Vec2(base.x(), base.z()));
  }

  void roomDressing() {
    const Vec3 lo = spec_.room_min, hi = spec_.room_max;
    // Baseboards.
    const int skirt = mat(colour(0.08, 0.08, 0.09));
    const Vec3 mid = 0.5f * (lo + hi), ext = 0.5f * (hi - lo);
    box(Vec3(mid.x(), 0.04f, hi.z() - 0.006f), Vec3(ext.x(), 0.04f, 0.006f), Mat3::Identity(), Vec3::Zero(), skirt);
    box(Vec3(lo.x() + 0.006f, 0.04f, mid.z()), Vec3(0.006f, 0.04f, ext.z()), Mat3::Identity(), Vec3::Zero(), skirt);
    box(Vec3(hi.x() - 0.006f, 0.04f, mid.z()), Vec3(0.006f, 0.04f, ext.z()), Mat3::Identity(), Vec3::Zero(), skirt);
    // Ceiling light panels on a 2.4 m grid.
    const int lamp = mat(colour(1.6, 1.6, 1.5), -1, Vec2(1, 1), true);
    for (float z = lo.z() + 1.2f; z < hi.z(); z += 2.4f)
      for (float x = lo.x() + 1.2f; x < hi.x(); x += 2.4f) {
        Mesh m = makeBox(Vec3(0.3f, 0.01f, 0.6f));
        m.transform(Mat3::Identity(), Vec3(x, hi.y() - 0.01f, z));
        m.casts_shadow = false;
        add(std::move(m), lamp);
      }
    // A door on a side wall.
    const float dz = static_cast<float>(rng_.uniform(lo.z() + 1.5, hi.z() - 1.0));
    const float side = rng_.chance(0.5) ? lo.x() + 0.02f : hi.x() - 0.02f;
    box(Vec3(side, 1.02f, dz), Vec3(0.02f, 1.02f, 0.46f), Mat3::Identity(), Vec3::Zero(),
        mat(colour(0.3, 0.18, 0.09), tex_wood_, Vec2(1 / 0.3f, 1 / 1.2f)));
    box(Vec3(side + (side < 0 ? 0.03f : -0.03f), 1.0f, dz + 0.36f), Vec3(0.02f, 0.012f, 0.06f), Mat3::Identity(), Vec3::Zero(), alu_);
    // Posters on the far and side walls.
    for (int i = 0; i < spec_.posters; ++i) {
      const float pw = static_cast<float>(rng_.uniform(0.4, 0.9)), ph = pw * static_cast<float>(rng_.uniform(0.8, 1.4));
      const float y = static_cast<float>(rng_.uniform(1.1, 1.6)) + ph / 2;
      const int m = mat(Vec3(1, 1, 1), s_->addTexture(posterTexture(rng_.next())), Vec2(1 / (2 * pw / 2), 1 / ph));
      const int wall = rng_.uniformInt(0, 2);
      if (wall == 0) {
        const float x = static_cast<float>(rng_.uniform(lo.x() + pw, hi.x() - pw));
        box(Vec3(x, y, hi.z() - 0.008f), Vec3(pw / 2, ph / 2, 0.006f), Mat3::Identity(), Vec3::Zero(), m);
      } else {
        const float z = static_cast<float>(rng_.uniform(lo.z() + 1.0, hi.z() - pw));
        const float x = wall == 1 ? lo.x() + 0.008f : hi.x() - 0.008f;
        box(Vec3(x, y, z), Vec3(0.006f, ph / 2, pw / 2), Mat3::Identity(), Vec3::Zero(), m);
      }
    }
  }

  bool freeSpot(const Vec2& p, float radius) const {
    for (const Rect2& r : obstacles_)
      if (r.contains(p, radius)) return false;
    for (const Vec2& k : keep_clear_)
      if ((k - p).norm() < radius + 0.45f) return false;
    // Keep the camera's lines of sight to the bags clear (deliberate occluders come from the spec).
    const Vec2 cams[2] = {Vec2(spec_.camera.start.x(), spec_.camera.start.z()), Vec2(spec_.camera.end.x(), spec_.camera.end.z())};
    for (const Vec2& cam : cams) {
      if ((p - cam).norm() < radius + 0.6f) return false;
      for (const Vec2& k : keep_clear_) {
        const Vec2 d = k - cam;
        const float f = std::clamp((p - cam).dot(d) / std::max(1e-6f, d.squaredNorm()), 0.0f, 1.0f);
        if ((cam + f * d - p).norm() < radius + 0.3f) return false;
      }
    }
    const Vec3 lo = spec_.room_min, hi = spec_.room_max;
    return p.x() > lo.x() + radius && p.x() < hi.x() - radius && p.y() > lo.z() + radius && p.y() < hi.z() - radius;
  }

  void clutter() {
    // Small things on the desks first, then floor things.
    for (const Frame2& d : desks_) {
      const int n = rng_.uniformInt(1, 3);
      for (int i = 0; i < n; ++i) {
        const Mat3 r = yawMatrix(d.yaw_deg);
        const Vec3 local(static_cast<float>(rng_.uniform(0.25, 0.9)) * d.half.x() * (rng_.chance(0.5) ? 1 : -1),
                         0, static_cast<float>(rng_.uniform(-0.8, 0.1)) * d.half.y());
        const Vec3 p = d.centre + r * local;
        bool clear = true;
        for (const Vec2& k : keep_clear_)
          if ((k - Vec2(p.x(), p.z())).norm() < 0.35f) clear = false;
        if (clear) smallThing(p, d.yaw_deg + static_cast<float>(rng_.uniform(-30, 30)));
      }
    }
    int placed = 0;
    for (int attempt = 0; attempt < 60 * std::max(1, spec_.clutter) && placed < spec_.clutter; ++attempt) {
      const Vec2 p(static_cast<float>(rng_.uniform(spec_.room_min.x(), spec_.room_max.x())),
                   static_cast<float>(rng_.uniform(spec_.room_min.z(), spec_.room_max.z())));
      const int kind = rng_.uniformInt(0, 2);
      const float radius = kind == 0 ? 0.17f : 0.3f;
      if (!freeSpot(p, radius)) continue;
      const float yaw = static_cast<float>(rng_.uniform(0, 90));
      if (kind == 0) {  // waste bin
        Mesh bin = makeCylinder(0.15f, 0.36f, 18, true);
        bin.transform(Mat3::Identity(), Vec3(p.x(), 0, p.y()));
        add(std::move(bin), mat(rng_.chance(0.5) ? colour(0.05, 0.08, 0.2) : colour(0.12, 0.12, 0.12)));
      } else {  // cardboard boxes, sometimes stacked
        const Vec3 half(static_cast<float>(rng_.uniform(0.15, 0.28)), static_cast<float>(rng_.uniform(0.1, 0.22)),
                        static_cast<float>(rng_.uniform(0.15, 0.25)));
        const int card = mat(colour(0.45, 0.3, 0.16), tex_cardboard_, Vec2(1 / (2 * half.x()), 1 / (2 * half.y())));
        box(Vec3(0, half.y(), 0), half, yawMatrix(yaw), Vec3(p.x(), 0, p.y()), card);
        if (rng_.chance(0.4)) {
          const Vec3 h2 = half * 0.7f;
          box(Vec3(0, 2 * half.y() + h2.y(), 0), h2, yawMatrix(yaw + 20), Vec3(p.x(), 0, p.y()), card);
        }
      }
      obstacles_.push_back({p, Vec2(radius, radius), 0});
      ++placed;
    }
  }

  void smallThing(const Vec3& p, float yaw) {
    const int kind = rng_.uniformInt(0, 3);
    if (kind == 0) {  // mug
      Mesh mug = makeCylinder(0.04f, 0.1f, 14, true);
      mug.transform(Mat3::Identity(), p);
      add(std::move(mug), mat(colour(rng_.uniform(0.05, 0.8), rng_.uniform(0.05, 0.8), rng_.uniform(0.05, 0.8))));
    } else if (kind == 1) {  // a stack of paper
      box(Vec3(0, 0.012f, 0), Vec3(0.105f, 0.012f, 0.148f), yawMatrix(yaw), p, mat(colour(0.8, 0.8, 0.78)));
    } else if (kind == 2) {  // books lying flat
      float y = 0;
      for (int i = 0; i < rng_.uniformInt(1, 3); ++i) {
        const float bh = static_cast<float>(rng_.uniform(0.015, 0.04));
        box(Vec3(0, y + bh / 2, 0), Vec3(0.1f, bh / 2, 0.14f), yawMatrix(yaw + static_cast<float>(rng_.uniform(-10, 10))), p,
            mat(colour(rng_.uniform(0.02, 0.6), rng_.uniform(0.02, 0.5), rng_.uniform(0.02, 0.5))));
        y += bh;
      }
    } else {  // a small box
      const Vec3 half(static_cast<float>(rng_.uniform(0.05, 0.12)), static_cast<float>(rng_.uniform(0.04, 0.1)),
                      static_cast<float>(rng_.uniform(0.05, 0.1)));
      box(Vec3(0, half.y(), 0), half, yawMatrix(yaw), p, mat(colour(0.45, 0.3, 0.16), tex_cardboard_, Vec2(4, 4)));
    }
  }

  const SequenceSpec& spec_;
  Rng rng_;
  std::unique_ptr<Scene> s_;
  std::vector<Rect2> obstacles_;
  std::vector<Frame2> desks_, chairs_;
  std::vector<Vec2> keep_clear_;
  int tex_carpet_ = -1, tex_plaster_ = -1, tex_fabric_ = -1, tex_wood_ = -1, tex_cardboard_ = -1, tex_keyboard_ = -1,
      tex_umbrella_ = -1;
  int metal_ = 0, dark_metal_ = 0, alu_ = 0;
};

}  // namespace

std::unique_ptr<Scene> buildScene(const SequenceSpec& spec, uint64_t seed) { return Builder(spec, seed).build(); }

}  // namespace rgbd::synth
