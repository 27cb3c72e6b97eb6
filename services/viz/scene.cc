#include "services/viz/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/lipm/support.hpp"
#include "common/service/convert.hpp"

namespace walk::viz {

namespace {

foxglove::Color rgba(double r, double g, double b, double a = 1.0) {
  foxglove::Color c;
  c.r(r);
  c.g(g);
  c.b(b);
  c.a(a);
  return c;
}

foxglove::Pose pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  foxglove::Pose out;
  out.position().x(p.x());
  out.position().y(p.y());
  out.position().z(p.z());
  const Eigen::Quaterniond n = q.normalized();
  out.orientation().x(n.x());
  out.orientation().y(n.y());
  out.orientation().z(n.z());
  out.orientation().w(n.w());
  return out;
}

foxglove::Point3 point(double x, double y, double z) {
  foxglove::Point3 p;
  p.x(x);
  p.y(y);
  p.z(z);
  return p;
}

foxglove::SpherePrimitive sphere(const Eigen::Vector3d& c, double diameter, const foxglove::Color& color) {
  foxglove::SpherePrimitive s;
  s.pose(pose(c));
  s.size().x(diameter);
  s.size().y(diameter);
  s.size().z(diameter);
  s.color(color);
  return s;
}

/// A closed outline (LINE_LOOP) of ground points at height z.
foxglove::LinePrimitive loop(const std::vector<Eigen::Vector2d>& pts, double z, double thickness,
                             const foxglove::Color& color) {
  foxglove::LinePrimitive l;
  l.type(foxglove::LINE_LOOP);
  l.pose(pose(Eigen::Vector3d::Zero()));
  l.thickness(thickness);
  l.scale_invariant(false);
  for (const auto& p : pts) l.points().push_back(point(p.x(), p.y(), z));
  l.color(color);
  return l;
}

foxglove::LinePrimitive strip(const std::vector<Eigen::Vector3d>& pts, double thickness, const foxglove::Color& color) {
  foxglove::LinePrimitive l;
  l.type(foxglove::LINE_STRIP);
  l.pose(pose(Eigen::Vector3d::Zero()));
  l.thickness(thickness);
  l.scale_invariant(false);
  for (const auto& p : pts) l.points().push_back(point(p.x(), p.y(), p.z()));
  l.color(color);
  return l;
}

std::vector<Eigen::Vector2d> boxOutline(const lipm::Box& b) {
  return {{b.x_min, b.y_min}, {b.x_max, b.y_min}, {b.x_max, b.y_max}, {b.x_min, b.y_max}};
}


foxglove::SceneEntity entity(const std::string& id, const foxglove::Time& stamp) {
  foxglove::SceneEntity e;
  e.timestamp(stamp);
  e.frame_id("world");
  e.id(id);
  e.frame_locked(false);
  return e;
}

// Ground-level drawing heights, a little apart so coplanar lines do not flicker.
constexpr double kZSole = 0.001;
constexpr double kZLimits = 0.002;
constexpr double kZSupport = 0.003;
constexpr double kZCop = 0.004;

}  // namespace

std::array<Eigen::Vector2d, 4> Sole::corners() const {
  const Eigen::Rotation2Dd r(yaw);
  const double hl = 0.5 * length, hw = 0.5 * width;
  return {centre + r * Eigen::Vector2d(-hl, -hw), centre + r * Eigen::Vector2d(hl, -hw),
          centre + r * Eigen::Vector2d(hl, hw), centre + r * Eigen::Vector2d(-hl, hw)};
}

std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

std::array<Sole, 2> plannedSoles(const msg::FootstepPlan& plan, double t) {
  std::array<Sole, 2> s;
  const msg::Vec3* init[2] = {&plan.initial_left(), &plan.initial_right()};
  std::array<double, 2> last_touchdown{{-1e300, -1e300}};
  for (int i = 0; i < 2; ++i) {
    s[i].centre = Eigen::Vector2d(init[i]->x(), init[i]->y());
    s[i].length = plan.foot_length();
    s[i].width = plan.foot_width();
    s[i].contact = true;
  }
  for (const auto& f : plan.footsteps()) {
    const int side = f.side() == msg::SIDE_LEFT ? 0 : 1;
    if (f.liftoff_time() <= t && t < f.touchdown_time()) s[side].contact = false;
    if (f.touchdown_time() <= t && f.touchdown_time() > last_touchdown[side]) {
      last_touchdown[side] = f.touchdown_time();
      s[side].centre = Eigen::Vector2d(f.position().x(), f.position().y());
      s[side].yaw = f.yaw();
    }
  }
  return s;
}

foxglove::Time toTime(double seconds) {
  foxglove::Time t;
  const double s = std::max(0.0, seconds);
  t.sec(static_cast<std::uint32_t>(std::floor(s)));
  t.nsec(static_cast<std::uint32_t>(std::min(999999999.0, std::round((s - std::floor(s)) * 1e9))));
  return t;
}

SceneBuilder::SceneBuilder(const SceneSettings& settings) : settings_(settings) {}

SceneBuilder::SceneBuilder(const SceneSettings& settings, const robot::RobotConfig& robot)
    : settings_(settings), model_(std::make_unique<robot::RobotModel>(robot)) {
  const auto& d = model_->description();
  for (const auto& v : d.visuals) shape_frames_.push_back(model_->frameIndex(v.link));
  for (const auto& b : d.bodies) body_frames_.push_back(model_->frameIndex(b.name));
  const robot::FootConfig* feet[2] = {&robot.left, &robot.right};
  for (int i = 0; i < 2; ++i) {
    sole_frames_[static_cast<std::size_t>(i)] = model_->frameIndex(feet[i]->sole_frame);
    const auto& box = d.collisionBox(feet[i]->link);
    sole_size_[static_cast<std::size_t>(i)] = box.size.head<2>();
  }
  q_ = model_->startConfiguration();
  v_ = Eigen::VectorXd::Zero(model_->nv());
}

SceneBuilder::~SceneBuilder() = default;
SceneBuilder::SceneBuilder(SceneBuilder&&) noexcept = default;

bool SceneBuilder::poseRobot(const SceneInputs& in) {
  if (!model_ || !in.truth || !in.state) return false;
  const msg::PlantState& s = *in.state;
  if (joint_of_state_.size() != s.joint_names().size()) {
    joint_of_state_.assign(s.joint_names().size(), -1);
    const auto& names = model_->jointNames();
    for (std::size_t i = 0; i < s.joint_names().size(); ++i) {
      const auto it = std::find(names.begin(), names.end(), s.joint_names()[i]);
      if (it != names.end()) joint_of_state_[i] = static_cast<int>(it - names.begin());
    }
  }
  const msg::GroundTruth& g = *in.truth;
  q_.head<3>() = service::toEigen(g.base_position());
  q_.segment<4>(3) << g.base_orientation().w(), g.base_orientation().x(), g.base_orientation().y(),
      g.base_orientation().z();
  for (std::size_t i = 0; i < joint_of_state_.size() && i < s.q().size(); ++i)
    if (joint_of_state_[i] >= 0) q_(7 + joint_of_state_[i]) = s.q()[i];
  model_->setState(q_, v_);
  return true;
}

std::vector<Sole> SceneBuilder::soles(const SceneInputs& in) {
  std::vector<Sole> out;
  if (poseRobot(in)) {
    for (std::size_t i = 0; i < 2; ++i) {
      const Eigen::Isometry3d x = model_->framePose(sole_frames_[i]);
      Sole s;
      s.centre = x.translation().head<2>();
      const Eigen::Vector3d ax = x.linear().col(0);
      s.yaw = std::atan2(ax.y(), ax.x());
      s.length = sole_size_[i].x();
      s.width = sole_size_[i].y();
      s.height = x.translation().z();
      s.contact = s.height < settings_.contact_height;
      out.push_back(s);
    }
  } else if (in.steps && in.truth) {
    const auto p = plannedSoles(*in.steps, in.truth->time());
    out.assign(p.begin(), p.end());
  }
  return out;
}

// The robot's links as primitives, posed by ground truth and the encoders (soles() posed it).
foxglove::SceneEntity SceneBuilder::robotEntity(const SceneInputs& in, const foxglove::Time& stamp) const {
  auto robot = entity("robot", stamp);
  if (model_ && in.truth && in.state) {
    const auto& d = model_->description();
    const auto grey = rgba(0.62, 0.66, 0.72, 0.9);
    for (std::size_t i = 0; i < d.visuals.size(); ++i) {
      const auto& v = d.visuals[i];
      const Eigen::Isometry3d x = model_->framePose(shape_frames_[i]) * v.link_to_shape;
      const auto p = pose(x.translation(), Eigen::Quaterniond(x.linear()));
      switch (v.kind) {
        case robot::VisualShape::Kind::Box: {
          foxglove::CubePrimitive c;
          c.pose(p);
          c.size().x(v.size.x());
          c.size().y(v.size.y());
          c.size().z(v.size.z());
          c.color(grey);
          robot.cubes().push_back(c);
          break;
        }
        case robot::VisualShape::Kind::Cylinder: {
          foxglove::CylinderPrimitive c;
          c.pose(p);
          c.size().x(v.size.x());
          c.size().y(v.size.y());
          c.size().z(v.size.z());
          c.bottom_scale(1.0);
          c.top_scale(1.0);
          c.color(grey);
          robot.cylinders().push_back(c);
          break;
        }
        case robot::VisualShape::Kind::Sphere: {
          auto s = sphere(x.translation(), v.size.x(), grey);
          s.pose(p);
          robot.spheres().push_back(s);
          break;
        }
      }
    }
  }
  return robot;
}

// The push: an arrow at the impact point, scaled by the impulse, for the impact's duration.
foxglove::SceneEntity SceneBuilder::pushEntity(const SceneInputs& in, double t, const foxglove::Time& stamp) const {
  auto push = entity("push", stamp);
  if (in.push && in.truth) {
    const auto& p = *in.push;
    const double shown = std::max(p.duration(), settings_.min_push_shown);
    // Half a plant tick of tolerance: plant times are sums of 1 ms steps, not exact multiples.
    constexpr double kHalfTick = 0.0005;
    if (t >= in.push_time - kHalfTick && t < in.push_time + shown - kHalfTick) {
      Eigen::Vector3d at = service::toEigen(in.truth->com_position());
      if (model_ && !p.body().empty()) {
        const auto& frames = model_->description().frames;
        const std::string body = p.body() == "trunk" ? model_->config().trunk_frame : p.body();
        for (std::size_t i = 0; i < frames.size(); ++i)
          if (frames[i].name == body) at = model_->framePose(static_cast<int>(i)) * service::toEigen(p.point());
      }
      Eigen::Vector3d dir = service::toEigen(p.direction());
      if (dir.norm() > 1e-9) {
        dir.normalize();
        const double len = std::max(0.02, settings_.arrow_per_impulse * p.impulse());
        foxglove::ArrowPrimitive a;
        a.pose(pose(at - len * dir, Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), dir)));
        a.head_length(std::min(0.1, 0.3 * len));
        a.shaft_length(len - a.head_length());
        a.shaft_diameter(0.02);
        a.head_diameter(0.05);
        a.color(rgba(0.9, 0.1, 0.6));
        push.arrows().push_back(a);
      }
      foxglove::KeyValuePair kv;
      kv.key("impulse_Ns");
      kv.value(std::to_string(p.impulse()));
      push.metadata().push_back(kv);
    }
  }
  return push;
}

// Time, tick, scheme and the plan's status above the CoM.
foxglove::SceneEntity SceneBuilder::statusEntity(const SceneInputs& in, double t, const foxglove::Time& stamp) const {
  auto status = entity("status", stamp);
  if (in.truth) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "t = %.3f s  tick %llu%s%s%s%s", t,
                  static_cast<unsigned long long>(in.truth->tick()), in.plan ? "  " : "",
                  in.plan ? in.plan->scheme().c_str() : "", in.plan ? " " : "", in.plan ? in.plan->status().c_str() : "");
    foxglove::TextPrimitive text;
    const Eigen::Vector3d c = service::toEigen(in.truth->com_position());
    text.pose(pose(Eigen::Vector3d(c.x(), c.y(), c.z() + 0.6)));
    text.billboard(true);
    text.font_size(14.0);
    text.scale_invariant(true);
    text.color(rgba(0.1, 0.1, 0.1));
    text.text(buf);
    status.texts().push_back(text);
    foxglove::KeyValuePair kt, kk;
    kt.key("time");
    kt.value(std::to_string(t));
    kk.key("tick");
    kk.value(std::to_string(in.truth->tick()));
    status.metadata().push_back(kt);
    status.metadata().push_back(kk);
  }
  return status;
}

foxglove::SceneUpdate SceneBuilder::scene(const SceneInputs& in, const foxglove::Time& stamp) {
  foxglove::SceneUpdate u;
  const double t = in.truth ? in.truth->time() : 0.0;
  const auto sole_list = soles(in);  // poses the robot too

  u.entities().push_back(robotEntity(in, stamp));

  auto soles = entity("soles", stamp);
  std::vector<Eigen::Vector2d> contact_points;
  for (const auto& s : sole_list) {
    const auto c = s.corners();
    soles.lines().push_back(loop({c.begin(), c.end()}, kZSole, 0.006,
                                 s.contact ? rgba(0.1, 0.1, 0.1) : rgba(0.55, 0.55, 0.55, 0.7)));
    if (s.contact) contact_points.insert(contact_points.end(), c.begin(), c.end());
  }
  u.entities().push_back(soles);

  auto support = entity("support_polygon", stamp);
  const auto hull = convexHull(contact_points);
  if (hull.size() >= 3) {
    support.lines().push_back(loop(hull, kZSupport, 0.004, rgba(0.1, 0.6, 0.2)));
    foxglove::TriangleListPrimitive fill;
    fill.pose(pose(Eigen::Vector3d::Zero()));
    for (std::size_t i = 1; i + 1 < hull.size(); ++i) {
      for (const auto* p : {&hull[0], &hull[i], &hull[i + 1]}) fill.points().push_back(point(p->x(), p->y(), kZSupport));
    }
    fill.color(rgba(0.1, 0.6, 0.2, 0.25));
    support.triangles().push_back(fill);
  }
  u.entities().push_back(support);

  auto com = entity("com", stamp);
  if (in.truth) {
    const Eigen::Vector3d c = service::toEigen(in.truth->com_position());
    com.spheres().push_back(sphere(c, 0.05, rgba(0.12, 0.35, 0.85)));
    com.spheres().push_back(sphere(Eigen::Vector3d(c.x(), c.y(), kZCop), 0.025, rgba(0.12, 0.35, 0.85)));
    com.lines().push_back(strip({c, Eigen::Vector3d(c.x(), c.y(), 0.0)}, 0.003, rgba(0.12, 0.35, 0.85, 0.6)));
  }
  if (in.com) com.spheres().push_back(sphere(service::toEigen(in.com->com_position()), 0.03, rgba(0.4, 0.7, 1.0, 0.8)));
  u.entities().push_back(com);

  auto cop = entity("cop", stamp);
  if (in.com) {
    const auto& p = in.com->cop();
    cop.spheres().push_back(sphere(Eigen::Vector3d(p.x(), p.y(), kZCop), 0.025, rgba(0.85, 0.1, 0.1)));
  }
  if (in.truth) {
    const auto& p = in.truth->cop();
    cop.spheres().push_back(sphere(Eigen::Vector3d(p.x(), p.y(), kZCop), 0.015, rgba(1.0, 0.55, 0.0)));
  }
  if (in.plan && !in.plan->horizon().empty()) {
    const auto& h = in.plan->horizon();
    cop.spheres().push_back(
        sphere(Eigen::Vector3d(h.front().cop_x(), h.front().cop_y(), kZCop), 0.02, rgba(0.1, 0.7, 0.1)));
    std::vector<Eigen::Vector3d> cops, coms;
    for (const auto& s : h) {
      cops.emplace_back(s.cop_x(), s.cop_y(), kZCop);
      coms.push_back(service::toEigen(s.com_position()));
    }
    cop.lines().push_back(strip(cops, 0.004, rgba(0.1, 0.7, 0.1, 0.8)));
    cop.lines().push_back(strip(coms, 0.004, rgba(0.12, 0.35, 0.85, 0.5)));
  }
  u.entities().push_back(cop);

  auto limits = entity("cop_limits", stamp);
  if (in.steps && !in.steps->phases().empty()) {
    try {
      const auto schedule = service::toSchedule(*in.steps);
      const lipm::Box& b = schedule.boundsAt(t);
      limits.lines().push_back(loop(boxOutline(b), kZLimits, 0.003, rgba(0.45, 0.45, 0.45)));
      limits.lines().push_back(loop(boxOutline(b.inset(settings_.inset)), kZLimits, 0.004, rgba(0.0, 0.0, 0.0)));
    } catch (const std::invalid_argument&) {
      // An invalid plan is drawn without limits; its steps are still drawn below.
    }
  }
  u.entities().push_back(limits);

  auto steps = entity("footsteps", stamp);
  if (in.steps) {
    for (const auto& f : in.steps->footsteps()) {
      Sole s;
      s.centre = Eigen::Vector2d(f.position().x(), f.position().y());
      s.yaw = f.yaw();
      s.length = in.steps->foot_length();
      s.width = in.steps->foot_width();
      const auto c = s.corners();
      steps.lines().push_back(loop({c.begin(), c.end()}, kZSole, 0.003,
                                   f.side() == msg::SIDE_LEFT ? rgba(0.2, 0.4, 0.9, 0.7) : rgba(0.9, 0.3, 0.3, 0.7)));
    }
  }
  u.entities().push_back(steps);

  u.entities().push_back(pushEntity(in, t, stamp));

  u.entities().push_back(statusEntity(in, t, stamp));
  return u;
}

foxglove::FrameTransforms SceneBuilder::transforms(const SceneInputs& in, const foxglove::Time& stamp) {
  foxglove::FrameTransforms out;
  const auto add = [&](const std::string& child, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
    foxglove::FrameTransform f;
    f.timestamp(stamp);
    f.parent_frame_id("world");
    f.child_frame_id(child);
    const auto ps = pose(p, q);
    f.translation(ps.position());
    f.rotation(ps.orientation());
    out.transforms().push_back(f);
  };
  if (in.truth) {
    const auto& o = in.truth->base_orientation();
    add("base", service::toEigen(in.truth->base_position()), Eigen::Quaterniond(o.w(), o.x(), o.y(), o.z()));
  }
  if (poseRobot(in)) {
    const auto& bodies = model_->description().bodies;
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const Eigen::Isometry3d x = model_->framePose(body_frames_[i]);
      add(bodies[i].name, x.translation(), Eigen::Quaterniond(x.linear()));
    }
  }
  return out;
}

}  // namespace walk::viz
