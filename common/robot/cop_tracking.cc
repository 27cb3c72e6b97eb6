#include "common/robot/cop_tracking.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace walk::robot {
namespace {

// x' = u - x / T over dt with u held (zero-order hold, exact): returns the new x.
double leakyStep(double x, double u, double leak, double dt) {
  const double a = std::exp(-dt / leak);
  return a * x + leak * (1.0 - a) * u;
}

void clampWithRate(double& x, double& rate, double limit) {
  if (x > limit) {
    x = limit;
    rate = std::min(rate, 0.0);
  } else if (x < -limit) {
    x = -limit;
    rate = std::max(rate, 0.0);
  }
}

Eigen::Matrix2d yawMatrix(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

}  // namespace

Eigen::Vector2d copOfWrench(const Eigen::Vector3d& f, const Eigen::Vector3d& m, const Eigen::Vector3d& a,
                            double ground_z) {
  // Moment about p = (px, py, ground_z): m + (a - p) x f; its x and y components vanish at
  // px = a_x - (m_y + h f_x) / f_z, py = a_y - (h f_y - m_x) / f_z, h = a_z - ground_z.
  const double h = a.z() - ground_z;
  return Eigen::Vector2d(a.x() - (m.y() + h * f.x()) / f.z(), a.y() - (h * f.y() - m.x()) / f.z());
}

CopTracking::CopTracking(const CopTrackingSettings& settings, double weight, double dt,
                         const Eigen::Vector2d& half_sole)
    : settings_(settings), weight_(weight), dt_(dt), half_sole_(half_sole) {
  const auto positive = [](const char* name, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      std::ostringstream os;
      os << "CopTracking: " << name << " = " << v << " must be > 0";
      throw std::invalid_argument(os.str());
    }
  };
  positive("weight [N]", weight);
  positive("dt [s]", dt);
  positive("ankle_leak [s]", settings.ankle_leak);
  positive("force_leak [s]", settings.force_leak);
  positive("air_leak [s]", settings.air_leak);
  positive("com_leak [s]", settings.com_leak);
  positive("max_com_offset [m]", settings.max_com_offset);
  positive("max_rotation [rad]", settings.max_rotation);
  positive("max_lift [m]", settings.max_lift);
  positive("touch_leak [s]", settings.touch_leak);
  if (!(settings.ankle_gain >= 0.0) || !(settings.force_gain >= 0.0) || !(settings.touch_gain >= 0.0) ||
      !(settings.sole_margin >= 0.0) ||
      !(settings.contact_fraction > 0.0 && settings.contact_fraction < 1.0))
    throw std::invalid_argument(
        "CopTracking: ankle_gain, force_gain, touch_gain and sole_margin must be >= 0, contact_fraction in (0, 1)");
  if (!(half_sole.minCoeff() > settings.sole_margin)) {
    std::ostringstream os;
    os << "CopTracking: sole_margin " << settings.sole_margin << " m leaves no sole (half sole " << half_sole.x()
       << " x " << half_sole.y() << " m)";
    throw std::invalid_argument(os.str());
  }
  reset();
}

void CopTracking::reset() {
  dz_ = 0.0;
  touch_[0] = touch_[1] = 0.0;
  out_ = CopTrackingOutput();
}

const CopTrackingOutput& CopTracking::update(const Eigen::Vector2d& desired_cop, const CopFootInput feet[2],
                                             double com_height, bool engaged) {
  const CopTrackingSettings& s = settings_;
  // Measured CoP per foot and of both.
  double fz_sum = 0.0;
  Eigen::Vector2d moment_sum = Eigen::Vector2d::Zero();
  for (int i = 0; i < 2; ++i) {
    CopFootOutput& o = out_.foot[i];
    const CopFootInput& f = feet[i];
    o.loaded = f.force.z() > s.contact_fraction * weight_ && f.force.allFinite() && f.moment.allFinite();
    o.measured_cop = o.loaded ? copOfWrench(f.force, f.moment, f.ankle, f.sole.z()) : Eigen::Vector2d(f.sole.head<2>());
    if (o.loaded) {
      fz_sum += f.force.z();
      moment_sum += f.force.z() * o.measured_cop;
    }
  }
  out_.any_loaded = fz_sum > 0.0;
  out_.measured_cop = out_.any_loaded ? Eigen::Vector2d(moment_sum / fz_sum) : Eigen::Vector2d::Zero();

  // Distribution of the desired CoP over the feet the plan has on the ground.
  const bool both = feet[0].planned_contact && feet[1].planned_contact;
  double share[2] = {feet[0].planned_contact ? 1.0 : 0.0, feet[1].planned_contact ? 1.0 : 0.0};
  // Each foot's desired CoP before its clamp to the sole: in single support the desired CoP; in
  // double support see below.
  Eigen::Vector2d target[2] = {desired_cop, desired_cop};
  if (both) {
    // The desired CoP's position u along the segment from the left to the right sole centre, and
    // where that segment leaves the left sole (u_l) and enters the right one (u_r), both soles
    // less the margin (support function of each sole's box along the segment). A CoP inside one
    // sole's reach loads that foot alone, so that the foot about to lift carries nothing at
    // lift-off; between the two, each foot presses at its inner edge and the load is split
    // linearly, the weighted CoPs summing to the desired one.
    const Eigen::Vector2d a = feet[0].sole.head<2>(), ab = feet[1].sole.head<2>() - a;
    const double len2 = ab.squaredNorm();
    if (len2 > 1e-12) {
      const double len = std::sqrt(len2);
      const Eigen::Vector2d d = ab / len;
      const Eigen::Vector2d lim = half_sole_ - Eigen::Vector2d::Constant(s.sole_margin);
      const auto reach = [&](double yaw) {
        const Eigen::Vector2d dl = yawMatrix(yaw).transpose() * d;
        return (std::fabs(dl.x()) * lim.x() + std::fabs(dl.y()) * lim.y()) / len;
      };
      const double u = (desired_cop - a).dot(ab) / len2;
      double u_l = reach(feet[0].yaw), u_r = 1.0 - reach(feet[1].yaw);
      if (u_l > u_r) u_l = u_r = 0.5;  // overlapping reaches (feet side by side and close)
      const double v = std::clamp(u_r > u_l ? (u - u_l) / (u_r - u_l) : (u < u_l ? 0.0 : 1.0), 0.0, 1.0);
      share[0] = 1.0 - v;
      share[1] = v;
      const Eigen::Vector2d perp = desired_cop - (a + u * ab);
      target[0] = a + std::min(u, u_l) * ab + perp;
      target[1] = a + std::max(u, u_r) * ab + perp;
    } else {
      share[0] = share[1] = 0.5;
    }
  }
  Eigen::Vector2d transfer = Eigen::Vector2d::Zero();
  for (int i = 0; i < 2; ++i) {
    CopFootOutput& o = out_.foot[i];
    const CopFootInput& f = feet[i];
    o.share = share[i];
    // The foot's desired CoP, kept inside its sole (foot axes).
    const Eigen::Matrix2d r = yawMatrix(f.yaw);
    Eigen::Vector2d local = r.transpose() * (target[i] - f.sole.head<2>());
    const Eigen::Vector2d lim = half_sole_ - Eigen::Vector2d::Constant(s.sole_margin);
    local = local.cwiseMax(-lim).cwiseMin(lim);
    o.desired_cop = f.sole.head<2>() + r * local;
    const bool down = f.planned_contact && o.loaded;
    const bool active = engaged && down;
    double u_roll = 0.0, u_pitch = 0.0;
    const double leak = down ? s.ankle_leak : s.air_leak;
    if (active) {
      // Ankle admittance: the torque error of this foot's CoP, scaled by its load (foot axes).
      const Eigen::Vector2d e = r.transpose() * (o.desired_cop - o.measured_cop);
      const double load = f.force.z() / weight_;
      u_pitch = s.ankle_gain * load * e.x();
      u_roll = -s.ankle_gain * load * e.y();
    }
    if (down) {
      // What the leak removes this tick goes into the CoM offset, weighted by the foot's load.
      const double removed = 1.0 - std::exp(-dt_ / leak);
      const Eigen::Vector2d w = r * Eigen::Vector2d(o.roll, o.pitch);
      const double h = com_height - (f.ankle.z() - f.sole.z());
      transfer += (f.force.z() / fz_sum) * removed * h * Eigen::Vector2d(-w.y(), w.x());
    }
    o.pitch = leakyStep(o.pitch, u_pitch, leak, dt_);
    o.roll = leakyStep(o.roll, u_roll, leak, dt_);
    o.pitch_rate = u_pitch - o.pitch / leak;
    o.roll_rate = u_roll - o.roll / leak;
    clampWithRate(o.pitch, o.pitch_rate, s.max_rotation);
    clampWithRate(o.roll, o.roll_rate, s.max_rotation);
  }

  // Foot force-difference control (double support, both feet loaded).
  double u_dz = 0.0, leak_dz = s.air_leak;
  if (both && out_.foot[0].loaded && out_.foot[1].loaded) {
    const double fl = feet[0].force.z(), fr = feet[1].force.z(), total = fl + fr;
    if (engaged) u_dz = -s.force_gain * ((share[0] * total - fl) - (share[1] * total - fr));
    leak_dz = s.force_leak;
  }
  dz_ = leakyStep(dz_, u_dz, leak_dz, dt_);
  double dz_rate = u_dz - dz_ / leak_dz;
  clampWithRate(dz_, dz_rate, s.max_lift);
  out_.com_offset = std::exp(-dt_ / s.com_leak) * out_.com_offset + transfer;
  out_.com_offset = out_.com_offset.cwiseMax(-s.max_com_offset).cwiseMin(s.max_com_offset);
  out_.foot[0].lift = 0.5 * dz_;
  out_.foot[1].lift = -0.5 * dz_;
  out_.foot[0].lift_rate = 0.5 * dz_rate;
  out_.foot[1].lift_rate = -0.5 * dz_rate;
  // Early touchdown: a foot down before its time is held up by its own force.
  for (int i = 0; i < 2; ++i) {
    const bool early = engaged && !feet[i].planned_contact && out_.foot[i].loaded;
    const double u = early ? s.touch_gain * feet[i].force.z() : 0.0;
    const double leak = early ? 1e6 : feet[i].planned_contact || !engaged ? s.touch_leak : s.air_leak;
    touch_[i] = std::clamp(leakyStep(touch_[i], u, leak, dt_), 0.0, s.max_lift);
    out_.foot[i].lift += touch_[i];
    out_.foot[i].lift_rate += u - touch_[i] / leak;
  }
  return out_;
}

}  // namespace walk::robot
