// The canonical walk of DESIGN.md in one process: plant + whole-body controller, with the CoM
// reference from a small ZMP preview controller (cart-table model) computed here.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

#include "sim/plant/plant.hpp"
#include "common/robot/wbc.hpp"

namespace walk::sim {
namespace {

using robot::Footstep;
using robot::FootstepPlan;
using robot::Side;

constexpr double kG = 9.81;

// Cart-table preview control (one axis): state [c, c', c''], input jerk, output ZMP
// p = c - h/g c''; u = -K x + sum_j f_j p_ref(k + j), gains from the discrete Riccati equation.
class Preview {
 public:
  Preview(double dt, double h, int n, double q, double r) : dt_(dt), n_(n) {
    a_ << 1, dt, dt * dt / 2, 0, 1, dt, 0, 0, 1;
    b_ << dt * dt * dt / 6, dt * dt / 2, dt;
    c_ << 1, 0, -h / kG;
    const Eigen::Matrix3d qm = c_.transpose() * q * c_;
    Eigen::Matrix3d p = qm;
    for (int it = 0; it < 200000; ++it) {
      const double s = r + (b_.transpose() * p * b_)(0, 0);
      const Eigen::Matrix3d pn = qm + a_.transpose() * p * a_ -
                                 (a_.transpose() * p * b_) * (b_.transpose() * p * a_) / s;
      if ((pn - p).norm() < 1e-12 * p.norm()) {
        p = pn;
        break;
      }
      p = pn;
    }
    const double s = r + (b_.transpose() * p * b_)(0, 0);
    k_ = (b_.transpose() * p * a_) / s;
    const Eigen::Matrix3d acl = a_ - b_ * k_;
    f_.resize(n);
    Eigen::Vector3d x = c_.transpose() * q;
    for (int j = 0; j < n; ++j) {
      f_(j) = (b_.transpose() * x)(0, 0) / s;
      x = acl.transpose() * x;
    }
  }
  // Advances the state one step given the future ZMP references p_ref(k+1..k+n).
  template <typename Ref>
  void step(Eigen::Vector3d& x, const Ref& ref, int k) const {
    double u = -(k_ * x)(0, 0);
    for (int j = 0; j < n_; ++j) u += f_(j) * ref(k + 1 + j);
    x = a_ * x + b_ * u;
  }
  double zmp(const Eigen::Vector3d& x) const { return c_ * x; }

 private:
  double dt_;
  int n_;
  Eigen::Matrix3d a_;
  Eigen::Vector3d b_;
  Eigen::RowVector3d c_, k_;
  Eigen::VectorXd f_;
};

struct Walk {
  FootstepPlan plan;
  std::vector<double> zmp_x, zmp_y;  // per ms, padded
};

// DESIGN.md canonical walk: double support to 2.5 s, six 0.7 s single supports (first on the
// right foot, so the left swings first), 0.1 s double supports, double support to 10 s.
Walk canonicalWalk(double step_length, double t_end, int pad) {
  Walk w;
  Eigen::Vector3d feet[2] = {Eigen::Vector3d(0, 0.10, 0), Eigen::Vector3d(0, -0.10, 0)};
  struct Phase { double t0, t1; Eigen::Vector2d p0, p1; };
  std::vector<Phase> phases;
  const auto centre = [&]() { return Eigen::Vector2d(0.5 * (feet[0] + feet[1]).head<2>()); };
  double t = 2.4;
  phases.push_back({0.0, t, centre(), centre()});
  for (int k = 0; k < 6; ++k) {
    const int swing = k % 2 == 0 ? 0 : 1;
    const int stance = 1 - swing;
    const double t_lift = 2.5 + 0.8 * k;
    // Transfer the ZMP onto the stance foot during the preceding double support.
    phases.push_back({t, t_lift, phases.back().p1, feet[stance].head<2>()});
    phases.push_back({t_lift, t_lift + 0.7, feet[stance].head<2>(), feet[stance].head<2>()});
    Footstep s;
    s.side = swing == 0 ? Side::Left : Side::Right;
    const double x = k < 5 ? feet[stance].x() + step_length : feet[stance].x();
    s.position = Eigen::Vector3d(x, feet[swing].y(), 0.0);
    s.liftoff_time = t_lift;
    s.touchdown_time = t_lift + 0.7;
    w.plan.steps.push_back(s);
    feet[swing] = s.position;
    t = t_lift + 0.7;
  }
  phases.push_back({t, t + 0.1, phases.back().p1, centre()});
  phases.push_back({t + 0.1, t_end + 10.0, centre(), centre()});
  const int n = static_cast<int>(std::lround(t_end * 1000)) + pad + 2;
  for (int i = 0; i < n; ++i) {
    const double ti = i * 1e-3;
    Eigen::Vector2d p = phases.back().p1;
    for (const Phase& ph : phases) {
      if (ti >= ph.t0 && ti < ph.t1) {
        const double u = (ti - ph.t0) / (ph.t1 - ph.t0);
        p = ph.p0 + u * (ph.p1 - ph.p0);
        break;
      }
    }
    w.zmp_x.push_back(p.x());
    w.zmp_y.push_back(p.y());
  }
  return w;
}

// Is p inside the convex hull of the given points (monotone chain hull)?
bool insideHull(std::vector<Eigen::Vector2d> pts, const Eigen::Vector2d& p, double margin) {
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  for (size_t i = 0; i < h.size(); ++i) {
    const Eigen::Vector2d& a = h[i];
    const Eigen::Vector2d& b = h[(i + 1) % h.size()];
    const Eigen::Vector2d e = (b - a).normalized();
    if (e.x() * (p - a).y() - e.y() * (p - a).x() < -margin) return false;
  }
  return true;
}

struct WalkResult {
  bool fell = false;
  double fall_time = -1;
  int cop_outside = 0;
  double max_cop_excursion = 0;
  Eigen::Vector3d final_left, final_right;
  double rtf = 0;
  double wbc_us = 0;
  double max_tilt = 0;
  long steps = 0, fails = 0;
  double cpu = 0;
};

WalkResult runWalk(double step_length, bool stabilizer, bool verbose) {
  PlantConfig pc;
  Plant plant(pc);
  plant.resetToStart();
  const robot::RobotConfig cfg = robot::loadRobotConfig(plant.config().robot_config);
  robot::WbcSettings ws;
  ws.stabilizer = stabilizer;
  ws.stabilizer_gain = 1.0;
  robot::WholeBodyController wbc(cfg, ws);
  const GroundTruth& gt0 = plant.groundTruth();
  wbc.reset(gt0.q);
  const double t_end = 10.0;
  const int n_preview = 1500;
  Walk w = canonicalWalk(step_length, t_end, n_preview);
  wbc.setPlan(w.plan);
  const Preview pv(1e-3, gt0.com_position.z(), n_preview, 1.0, 1e-8);
  Eigen::Vector3d cx(gt0.com_position.x(), 0, 0), cy(gt0.com_position.y(), 0, 0);
  const double cz = gt0.com_position.z();
  const auto rx = [&](int i) { return w.zmp_x[static_cast<size_t>(i)]; };
  const auto ry = [&](int i) { return w.zmp_y[static_cast<size_t>(i)]; };
  robot::RobotModel truth_model(cfg);
  const int lf = truth_model.frameIndex(cfg.left.sole_frame), rf = truth_model.frameIndex(cfg.right.sole_frame);
  WalkResult res;
  JointCommand cmd;
  const double mg = plant.model().totalMass() * kG;
  double wbc_time = 0;
  const int ticks = static_cast<int>(std::lround(t_end * 1000));
  for (int k = 0; k < ticks; ++k) {
    const GroundTruth& gt = plant.groundTruth();
    robot::WbcInput in;
    in.time = plant.time();
    in.q = gt.q;
    in.v = gt.v;
    in.measured_com = gt.com_position;
    in.com.position = Eigen::Vector3d(cx(0), cy(0), cz);
    in.com.velocity = Eigen::Vector3d(cx(1), cy(1), 0);
    in.com.acceleration = Eigen::Vector3d(cx(2), cy(2), 0);
    const auto t0 = std::chrono::steady_clock::now();
    const robot::WbcOutput& out = wbc.step(in);
    wbc_time += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cmd.q_ref = out.q_ref;
    cmd.qd_ref = out.qd_ref;
    cmd.tau_ff = out.tau_ff;
    plant.step(cmd);
    pv.step(cx, rx, k);
    pv.step(cy, ry, k);
    const GroundTruth& g = plant.groundTruth();
    res.max_tilt = std::max(res.max_tilt, g.trunk_tilt);
    if (g.fall && !res.fell) {
      res.fell = true;
      res.fall_time = g.time;
      break;
    }
    // CoP inside the hull of the soles in contact.
    truth_model.setState(g.q, g.v);
    std::vector<Eigen::Vector2d> corners;
    for (int s = 0; s < 2; ++s) {
      const double fz = s == 0 ? g.normal_force_left : g.normal_force_right;
      if (fz < 0.01 * mg) continue;
      const Eigen::Isometry3d x = truth_model.framePose(s == 0 ? lf : rf);
      for (double sx : {-0.12, 0.12})
        for (double sy : {-0.07, 0.07}) corners.push_back((x * Eigen::Vector3d(sx, sy, 0)).head<2>());
    }
    if (!corners.empty() && !insideHull(corners, g.cop.head<2>(), 1e-3)) {
      ++res.cop_outside;
    }
    if (verbose && k % 100 == 0) {
      std::printf("t %.2f com %.3f %.3f %.3f ref %.3f %.3f cop %.3f %.3f zmp %.3f %.3f fz %.0f %.0f tilt %.3f stance %d ik %.1e steps %ld\n",
                  g.time, g.com_position.x(), g.com_position.y(), g.com_position.z(), cx(0), cy(0),
                  g.cop.x(), g.cop.y(), out.zmp.x(), out.zmp.y(), g.normal_force_left,
                  g.normal_force_right, g.trunk_tilt, out.stance, out.ik_error, plant.integratorSteps());
    }
  }
  truth_model.setState(plant.groundTruth().q, plant.groundTruth().v);
  res.final_left = truth_model.framePose(lf).translation();
  res.final_right = truth_model.framePose(rf).translation();
  res.rtf = plant.realTimeFactor();
  res.cpu = plant.cpuTimePerSimSecond();
  res.steps = plant.integratorSteps();
  res.fails = plant.integratorErrorTestFailures();
  res.wbc_us = 1e6 * wbc_time / ticks;
  return res;
}

void checkWalk(double step_length, bool stabilizer) {
  const bool verbose = std::getenv("WALK_VERBOSE") != nullptr;
  const WalkResult r = runWalk(step_length, stabilizer, verbose);
  std::printf("step %.2f m, stabilizer %d: fell %d (t %.3f) cop-outside ticks %d, max tilt %.3f rad, final left (%.3f %.3f) right (%.3f %.3f), plant %.2f x real time (cpu %.3f s per simulated s), wbc %.1f us/tick, integrator steps %ld (%ld error-test failures)\n",
              step_length, stabilizer, r.fell, r.fall_time, r.cop_outside, r.max_tilt, r.final_left.x(), r.final_left.y(),
              r.final_right.x(), r.final_right.y(), r.rtf, r.cpu, r.wbc_us, r.steps, r.fails);
  EXPECT_FALSE(r.fell) << "fell at t = " << r.fall_time;
  EXPECT_EQ(r.cop_outside, 0);
  const double x_end = step_length * 5;
  EXPECT_NEAR(r.final_left.x(), x_end, 0.03);
  EXPECT_NEAR(r.final_right.x(), x_end, 0.03);
  EXPECT_NEAR(r.final_left.y(), 0.10, 0.03);
  EXPECT_NEAR(r.final_right.y(), -0.10, 0.03);
  EXPECT_LT(r.max_tilt, 20.0 * M_PI / 180.0);
}

// Open loop on the CoM (the preview reference streamed as in the `tracking` scheme): works in
// place; forward, the real CoM drifts from the reference and the robot falls after the last
// step, so the forward walk turns on the WBC's CoM stabilizer.
// Standing still, the ankle sensors of the physical plant carry the weight the controller plans
// for: the feed-forward torques from the measured wrenches (WbcSettings::measured_wrenches)
// agree with the ones from the planned wrenches.
TEST(WalkInProcess, MeasuredWrenchesGiveThePlannedTorquesWhenStanding) {
  PlantConfig pc;
  Plant plant(pc);
  plant.resetToStart();
  const robot::RobotConfig cfg = robot::loadRobotConfig(plant.config().robot_config);
  robot::WholeBodyController wbc(cfg, robot::WbcSettings());
  wbc.reset(plant.groundTruth().q);
  wbc.setPlan(FootstepPlan());
  const Eigen::Vector3d c0 = plant.groundTruth().com_position;
  JointCommand cmd;
  std::vector<double> planned, measured;
  for (int k = 0; k < 1500; ++k) {
    robot::WbcInput in;
    in.time = plant.time();
    in.com.position = c0;
    const robot::WbcOutput& out = wbc.step(in);
    planned = out.tau_ff;
    const Sensors& s = plant.sensors();
    const Eigen::Vector3d f[2] = {s.ankle_left.force, s.ankle_right.force};
    const Eigen::Vector3d t[2] = {s.ankle_left.torque, s.ankle_right.torque};
    measured = wbc.feedForwardWithMeasuredWrenches(f, t).tau_ff;
    cmd.q_ref = out.q_ref;
    cmd.qd_ref = out.qd_ref;
    cmd.tau_ff = planned;
    plant.step(cmd);
  }
  ASSERT_EQ(planned.size(), measured.size());
  double worst = 0, largest = 0;
  for (std::size_t j = 0; j < planned.size(); ++j) {
    worst = std::max(worst, std::fabs(planned[j] - measured[j]));
    largest = std::max(largest, std::fabs(planned[j]));
  }
  std::printf("standing 1.5 s: largest joint torque %.2f N m, largest planned - measured %.3f N m\n", largest, worst);
  EXPECT_GT(largest, 5.0);
  // README: 0.011 N m of 29 N m (the plant is deterministic: this is that number with a margin of 3).
  EXPECT_LT(worst, 0.03);
}

TEST(WalkInProcess, StepsInPlace) { checkWalk(0.0, false); }
TEST(WalkInProcess, WalksForwardWithStabilizer) { checkWalk(0.2, true); }

}  // namespace
}  // namespace walk::sim
