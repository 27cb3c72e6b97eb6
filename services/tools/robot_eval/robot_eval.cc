#include "services/tools/robot_eval/robot_eval.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>

#include "common/lipm/plant_period.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/types.hpp"
#include "common/plot/figure.hpp"
#include "common/robot/robot_model.hpp"
#include "common/service/convert.hpp"
#include "services/tools/recording/recording.hpp"

namespace walk::sim {

namespace {


// Signed distance of p inside the convex hull of pts (negative outside).
double hullMargin(std::vector<Eigen::Vector2d> pts, const Eigen::Vector2d& p) {
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  double m = 1e9;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const Eigen::Vector2d e = (h[(i + 1) % h.size()] - h[i]).normalized();
    m = std::min(m, e.x() * (p - h[i]).y() - e.y() * (p - h[i]).x());
  }
  return m;
}

}  // namespace

std::string RobotEvaluation::toJson() const {
  std::ostringstream os;
  os << std::setprecision(6) << "{\"survived\":" << (survived ? "true" : "false") << ",\"reason\":\"" << reason
     << "\",\"fell\":" << (fell ? "true" : "false") << ",\"max_tilt_deg\":" << max_tilt_deg
     << ",\"min_com_height\":" << min_com_height << ",\"min_support_margin\":" << min_support_margin
     << ",\"ticks_outside_support\":" << ticks_outside_support << ",\"max_cop_vs_lipm\":" << max_cop_vs_lipm
     << ",\"max_cop_vs_lipm_time\":" << max_cop_vs_lipm_time << ",\"rms_cop_vs_lipm\":" << rms_cop_vs_lipm
     << ",\"max_cop_vs_lipm_between_touchdowns\":" << max_cop_vs_lipm_between_touchdowns
     << ",\"max_cop_vs_lipm_between_touchdowns_time\":" << max_cop_vs_lipm_between_touchdowns_time
     << ",\"max_model_cop_vs_lipm\":" << max_model_cop_vs_lipm
     << ",\"max_model_cop_vs_lipm_time\":" << max_model_cop_vs_lipm_time
     << ",\"max_model_cop_vs_lipm_x\":" << max_model_cop_vs_lipm_x << ",\"max_model_cop_vs_lipm_x_time\":"
     << max_model_cop_vs_lipm_x_time << ",\"max_model_cop_vs_lipm_y\":" << max_model_cop_vs_lipm_y
     << ",\"max_model_cop_vs_lipm_y_time\":" << max_model_cop_vs_lipm_y_time
     << ",\"max_model_cop_vs_lipm_between_touchdowns_x\":" << max_model_cop_vs_lipm_between_touchdowns_x
     << ",\"max_model_cop_vs_lipm_between_touchdowns_y\":" << max_model_cop_vs_lipm_between_touchdowns_y
     << ",\"rms_model_cop_vs_lipm\":" << rms_model_cop_vs_lipm
     << ",\"max_uncorrected_cop_vs_lipm_x\":" << max_uncorrected_cop_vs_lipm_x
     << ",\"max_uncorrected_cop_vs_lipm_y\":" << max_uncorrected_cop_vs_lipm_y << ",\"model_cop_ticks\":" << model_cop_ticks
     << ",\"rms_com_position\":" << rms_com_position << ",\"rms_com_velocity\":" << rms_com_velocity
     << ",\"max_com_position\":" << max_com_position << ",\"max_com_velocity\":" << max_com_velocity
     << ",\"final_com_speed\":" << final_com_speed << ",\"steps_planned\":" << steps_planned << ",\"steps_done\":" << steps_done << ",\"final_left\":["
     << final_feet[0].x() << "," << final_feet[0].y() << "],\"final_right\":[" << final_feet[1].x() << ","
     << final_feet[1].y() << "],\"planned_left\":[" << planned_feet[0].x() << "," << planned_feet[0].y()
     << "],\"planned_right\":[" << planned_feet[1].x() << "," << planned_feet[1].y()
     << "],\"touchdowns\":" << touchdowns.size() << ",\"touchdowns_missed\":" << touchdowns_missed
     << ",\"max_touchdown_delay_ms\":" << 1e3 * max_touchdown_delay << ",\"touchdown_list\":[";
  for (std::size_t i = 0; i < touchdowns.size(); ++i)
    os << (i ? "," : "") << "{\"foot\":\"" << (touchdowns[i].foot == 0 ? "left" : "right") << "\",\"truth\":"
       << touchdowns[i].truth << ",\"detected\":" << touchdowns[i].detected << "}";
  os << "]"
     << ",\"truncated\":" << (truncated ? "true" : "false") << "}";
  return os.str();
}

namespace {

// What the evaluation takes from a robot recording: the shared reader's streams and tick table,
// the estimator's and walk-wbc's fields per tick, the impacts and the footstep plan.
struct Recorded {
  const recording::Recording& in;
  std::map<std::uint64_t, RobotTick> ticks;        // the estimator's and walk-wbc's fields filled in
  std::vector<std::pair<double, double>> impacts;  // [start, end + impact window]
  msg::FootstepPlan steps;                         // the last valid plan, feet as adapted last
  bool have_steps = false;
  lipm::SupportSchedule schedule;
};

Recorded prepare(const recording::Recording& in, double impact_window) {
  Recorded rec{in, {}, {}, {}, false, {}};
  if (in.truth.empty()) {
    std::string files;
    for (const auto& f : in.files) files += (files.empty() ? "" : ",") + f;
    throw std::runtime_error(files + ": no plant/ground_truth samples");
  }
  for (const auto& [k, row] : rec.in.ticks) {
    if (row.estimate != recording::TickRow::kNone) {
      const msg::ComState& s = rec.in.estimates[row.estimate].msg;
      RobotTick& r = rec.ticks[k];
      r.have_estimate = true;
      r.est_com = service::toEigen(s.com_position());
      r.est_vel = service::toEigen(s.com_velocity());
      r.est_cop = service::toEigen(s.cop()).head<2>();
      r.est_stance = s.stance();
    }
    if (row.diagnostics != recording::TickRow::kNone) {
      const msg::WbcDiagnostics& c = rec.in.diagnostics[row.diagnostics].msg;
      RobotTick& r = rec.ticks[k];
      r.have_model_cop = true;
      r.model_cop = Eigen::Vector2d(c.model_cop().x(), c.model_cop().y());
      r.model_lipm_cop = Eigen::Vector2d(c.model_lipm_cop().x(), c.model_lipm_cop().y());
      r.model_cop_uncorrected = Eigen::Vector2d(c.model_cop_uncorrected().x(), c.model_cop_uncorrected().y());
    }
  }
  for (const auto& s : rec.in.footstep_plans) {
    try {
      rec.schedule = service::toSchedule(s.msg);
      rec.steps = s.msg;
      rec.have_steps = true;
    } catch (const std::invalid_argument&) {
    }
  }
  for (const auto& s : rec.in.perturbations)
    rec.impacts.emplace_back(s.msg.time(), s.msg.time() + s.msg.duration() + impact_window);
  // The adaptive scheme moves the footsteps: the last plan's adapted ones are where and when the
  // feet landed (touchdown windows, final feet).
  const recording::Sample<msg::ComPlan>* last_plan = nullptr;
  for (const auto& s : rec.in.plans)
    if (!s.msg.horizon().empty() && (last_plan == nullptr || s.msg.tick() >= last_plan->msg.tick())) last_plan = &s;
  if (rec.have_steps && last_plan != nullptr) {
    const auto& adapted = last_plan->msg.footsteps();
    if (!adapted.empty() && adapted.size() == rec.steps.footsteps().size()) rec.steps.footsteps(adapted);
  }
  return rec;
}

// The plan in force at tick k (the last one at or before it), its state k - plan_tick ticks on by
// eq. (3) with the plan's jerk, and its CoP (1); nothing when the plan is older than 100 ms.
void planAt(const recording::Recording& in, std::uint64_t k, RobotTick& r) {
  const recording::Sample<msg::ComPlan>* s = in.planInForce(k, 100);
  if (s == nullptr) return;
  const std::uint64_t plan_tick = s->msg.tick();
  const msg::ComPlan& plan = s->msg;
  const auto& h = plan.horizon()[0];
  const double t = static_cast<double>(k - plan_tick) * kPlantPeriod;
  lipm::LipmParams lp;
  lp.com_height = h.com_position().z();
  const service::AxisStates s0 = service::toLipmStates(h);
  const lipm::State xs = lipm::integrate(s0.x, plan.jerk().x(), t);
  const lipm::State ys = lipm::integrate(s0.y, plan.jerk().y(), t);
  r.lipm_com = Eigen::Vector2d(xs(0), ys(0));
  r.lipm_cop = Eigen::Vector2d(lipm::cop(lp, xs), lipm::cop(lp, ys));
  r.have_plan = true;
}

// The robot's true support at one tick: the model posed by ground truth and the encoders, the
// feet loaded above 1% of the weight (ankle force plus the foot's own weight), their soles'
// corners (the collision boxes' bottom faces) and the CoP's margin inside their hull.
class Support {
 public:
  explicit Support(const std::string& robot_config)
      : cfg_(robot::loadRobotConfig(robot_config.empty() ? robot::defaultRobotConfigPath() : robot_config)),
        model_(cfg_),
        q_(model_.nq()),
        v_(Eigen::VectorXd::Zero(model_.nv())) {
    const robot::RobotDescription& d = model_.description();
    sole_[0] = model_.frameIndex(cfg_.left.sole_frame);
    sole_[1] = model_.frameIndex(cfg_.right.sole_frame);
    box_[0] = &d.collisionBox(cfg_.left.link);
    box_[1] = &d.collisionBox(cfg_.right.link);
    foot_frame_[0] = model_.frameIndex(cfg_.left.link);
    foot_frame_[1] = model_.frameIndex(cfg_.right.link);
    for (int i = 0; i < 2; ++i) foot_mass_[i] = d.bodies[static_cast<std::size_t>(box_[i]->body)].mass;
    mg_ = model_.totalMass() * 9.81;
  }
  int numJoints() const { return model_.numJoints(); }

  /// Fills r's feet and support margin; `final_feet` gets the soles' positions. False when no
  /// foot is loaded (no support: the margin is -1).
  bool measure(const msg::GroundTruth& g, const msg::PlantState& s, RobotTick& r, Eigen::Vector3d final_feet[2]) {
    const robot::RobotDescription& d = model_.description();
    r.have_state = true;
    q_.head<3>() = service::toEigen(g.base_position());
    q_.segment<4>(3) << g.base_orientation().w(), g.base_orientation().x(), g.base_orientation().y(),
        g.base_orientation().z();
    for (int j = 0; j < model_.numJoints(); ++j) q_(7 + j) = s.q()[static_cast<std::size_t>(j)];
    model_.setState(q_, v_);
    std::vector<Eigen::Vector2d> corners;
    const msg::Wrench* w[2] = {&s.ankle_left(), &s.ankle_right()};
    for (int i = 0; i < 2; ++i) {
      const Eigen::Isometry3d xs = model_.framePose(sole_[i]);
      final_feet[i] = xs.translation();
      r.fz[i] = w[i]->force().z() + foot_mass_[i] * 9.81;
      if (r.fz[i] < 0.01 * mg_) continue;
      ++r.feet_in_contact;
      const Eigen::Isometry3d xb = model_.framePose(foot_frame_[i]) *
                                   d.frames[static_cast<std::size_t>(foot_frame_[i])].body_to_frame.inverse() *
                                   box_[i]->body_to_box;
      const Eigen::Vector3d hs = 0.5 * box_[i]->size;
      for (double sx : {-1.0, 1.0})
        for (double sy : {-1.0, 1.0}) corners.push_back((xb * Eigen::Vector3d(sx * hs.x(), sy * hs.y(), -hs.z())).head<2>());
    }
    r.support_margin = corners.empty() ? -1.0 : hullMargin(corners, r.cop);
    return !corners.empty();
  }

 private:
  robot::RobotConfig cfg_;
  robot::RobotModel model_;
  int sole_[2] = {-1, -1}, foot_frame_[2] = {-1, -1};
  const robot::CollisionBox* box_[2] = {nullptr, nullptr};
  double foot_mass_[2] = {0, 0};
  double mg_ = 0;
  Eigen::VectorXd q_, v_;
};

// Sums of squares for the RMS figures.
struct Sums {
  double com_position = 0, com_velocity = 0, cop = 0, model_cop = 0;
  int estimates = 0, cops = 0;
};

// Fig. 2 and the contact CoP against the plan at one tick, outside the impacts and the start.
void compareCops(const RobotTick& r, const Recorded& rec, double start_transient, RobotEvaluation& e, Sums& sums) {
  if (r.in_impact || r.t < start_transient) return;
  // Within a swing foot's touchdown (its time - 20 ms to + 60 ms), on the walk as adapted last.
  bool touchdown = false;
  if (rec.have_steps)
    for (const auto& st : rec.steps.footsteps())
      touchdown = touchdown || (r.t >= st.touchdown_time() - 0.02 && r.t <= st.touchdown_time() + 0.06);
  if (r.have_model_cop) {
    const Eigen::Vector2d dm = r.model_cop - r.model_lipm_cop;
    const Eigen::Vector2d du = r.model_cop_uncorrected - r.model_lipm_cop;
    e.max_uncorrected_cop_vs_lipm_x = std::max(e.max_uncorrected_cop_vs_lipm_x, std::fabs(du.x()));
    e.max_uncorrected_cop_vs_lipm_y = std::max(e.max_uncorrected_cop_vs_lipm_y, std::fabs(du.y()));
    const double mm = dm.cwiseAbs().maxCoeff();
    sums.model_cop += dm.squaredNorm();
    ++e.model_cop_ticks;
    if (mm > e.max_model_cop_vs_lipm) {
      e.max_model_cop_vs_lipm = mm;
      e.max_model_cop_vs_lipm_time = r.t;
    }
    if (std::fabs(dm.x()) > e.max_model_cop_vs_lipm_x) {
      e.max_model_cop_vs_lipm_x = std::fabs(dm.x());
      e.max_model_cop_vs_lipm_x_time = r.t;
    }
    if (std::fabs(dm.y()) > e.max_model_cop_vs_lipm_y) {
      e.max_model_cop_vs_lipm_y = std::fabs(dm.y());
      e.max_model_cop_vs_lipm_y_time = r.t;
    }
    if (!touchdown) {
      e.max_model_cop_vs_lipm_between_touchdowns_x =
          std::max(e.max_model_cop_vs_lipm_between_touchdowns_x, std::fabs(dm.x()));
      e.max_model_cop_vs_lipm_between_touchdowns_y =
          std::max(e.max_model_cop_vs_lipm_between_touchdowns_y, std::fabs(dm.y()));
    }
  }
  if (r.have_plan) {
    const Eigen::Vector2d dc = r.cop - r.lipm_cop;
    const double m = dc.cwiseAbs().maxCoeff();
    sums.cop += dc.squaredNorm();
    ++sums.cops;
    if (m > e.max_cop_vs_lipm) {
      e.max_cop_vs_lipm = m;
      e.max_cop_vs_lipm_time = r.t;
    }
    if (!touchdown && m > e.max_cop_vs_lipm_between_touchdowns) {
      e.max_cop_vs_lipm_between_touchdowns = m;
      e.max_cop_vs_lipm_between_touchdowns_time = r.t;
    }
  }
}

// Touchdowns in the ground truth, and when the estimator saw each foot in contact.
void detectTouchdowns(const std::map<std::uint64_t, RobotTick>& ticks, RobotEvaluation& e) {
  std::vector<const RobotTick*> seq;
  seq.reserve(ticks.size());
  for (const auto& [k, r] : ticks)
    if (k == r.tick) seq.push_back(&r);
  const auto inContact = [](int stance, int foot) { return stance == 2 || stance == foot; };
  for (int i = 0; i < 2; ++i) {
    double off_since = -1.0;
    for (std::size_t n = 0; n < seq.size(); ++n) {
      const RobotTick& r = *seq[n];
      if (r.truth_fz[i] <= RobotEvaluation::kLiftoffForce) {
        if (off_since < 0.0) off_since = r.t;
        continue;
      }
      if (r.truth_fz[i] <= RobotEvaluation::kTouchdownForce) continue;  // touching, not yet loaded
      if (off_since >= 0.0 && r.t - off_since >= 0.02 && !r.in_impact) {
        RobotEvaluation::Touchdown td;
        td.foot = i;
        td.truth = r.t;
        // The estimator's contact before the touchdown counts only if it began within 20 ms.
        std::size_t m = n;
        while (m > 0 && seq[m - 1]->t > r.t - 0.02 && seq[m - 1]->est_stance >= 0 &&
               inContact(seq[m - 1]->est_stance, i))
          --m;
        for (; m < seq.size() && seq[m]->t <= r.t + 0.1; ++m)
          if (seq[m]->est_stance >= 0 && inContact(seq[m]->est_stance, i)) {
            td.detected = seq[m]->t;
            break;
          }
        if (td.detected < 0.0) {
          ++e.touchdowns_missed;
        } else {
          td.delay = td.detected - td.truth;
          e.max_touchdown_delay = std::max(e.max_touchdown_delay, std::fabs(td.delay));
        }
        e.touchdowns.push_back(td);
      }
      off_since = -1.0;
    }
  }
}

// The planned feet and the steps done: the last footsteps of each foot land where planned: every
// step is done (earlier ones were needed to get there); otherwise count none of that foot's steps.
void countSteps(const msg::FootstepPlan& steps, RobotEvaluation& e) {
  e.planned_feet[0] = service::toEigen(steps.initial_left());
  e.planned_feet[1] = service::toEigen(steps.initial_right());
  for (const auto& s : steps.footsteps()) {
    ++e.steps_planned;
    e.planned_feet[s.side() == msg::SIDE_LEFT ? 0 : 1] = service::toEigen(s.position());
  }
  for (int i = 0; i < 2; ++i) {
    const bool ok = (e.final_feet[i] - e.planned_feet[i]).head<2>().norm() < 0.03;
    int n = 0;
    for (const auto& s : steps.footsteps()) n += (s.side() == (i == 0 ? msg::SIDE_LEFT : msg::SIDE_RIGHT)) ? 1 : 0;
    if (ok) e.steps_done += n;
  }
}

// The verdict: every reason the run did not survive, or none.
void judge(RobotEvaluation& e, bool have_steps, bool cut_short, double last_time) {
  std::ostringstream why;
  if (e.truncated) why << "recording truncated (" << e.truncation << "), judged up to t = " << last_time << " s; ";
  if (e.fell) why << "fall flag raised; ";
  if (e.max_tilt_deg >= 20.0) why << "trunk tilt " << e.max_tilt_deg << " deg >= 20; ";
  if (e.min_com_height <= 0.6) why << "CoM height " << e.min_com_height << " m <= 0.6; ";
  if (e.ticks_outside_support > 0)
    why << "CoP outside the true support on " << e.ticks_outside_support << " ticks (by up to " << -e.min_support_margin
        << " m); ";
  if (!have_steps) why << "no footstep plan recorded; ";
  else if (cut_short && e.final_com_speed >= 0.05) why << "not at rest at the end (CoM speed " << e.final_com_speed << " m/s); ";
  else if (!cut_short && e.steps_done < e.steps_planned) why << e.steps_done << " of " << e.steps_planned << " steps done; ";
  e.reason = why.str();
  if (!e.reason.empty()) e.reason.resize(e.reason.size() - 2);
  e.survived = e.reason.empty();
}

}  // namespace

RobotEvaluation evaluateRobotRecording(const std::string& path, const std::string& robot_config, double impact_window,
                                       double start_transient, double edge_tolerance, bool cut_short) {
  return evaluateRobot(recording::read(path), robot_config, impact_window, start_transient, edge_tolerance, cut_short);
}

RobotEvaluation evaluateRobot(const recording::Recording& in, const std::string& robot_config, double impact_window,
                              double start_transient, double edge_tolerance, bool cut_short) {
  Recorded rec = prepare(in, impact_window);
  Support support(robot_config);
  RobotEvaluation e;
  e.truncated = rec.in.truncated;
  e.truncation = rec.in.truncation;
  Sums sums;
  const msg::GroundTruth* last = nullptr;
  for (const auto& [k, row] : rec.in.ticks) {
    if (row.truth == recording::TickRow::kNone) continue;
    const msg::GroundTruth& g = rec.in.truth[row.truth].msg;
    last = &g;
    RobotTick& r = rec.ticks[k];
    r.tick = k;
    r.t = g.time();
    r.com = service::toEigen(g.com_position());
    r.com_vel = service::toEigen(g.com_velocity());
    r.cop = service::toEigen(g.cop()).head<2>();
    r.fall = g.fall();
    r.tilt = g.trunk_tilt();
    r.truth_fz[0] = g.normal_force_left();
    r.truth_fz[1] = g.normal_force_right();
    for (const auto& [a, b] : rec.impacts) r.in_impact = r.in_impact || (r.t >= a && r.t <= b);
    e.fell = e.fell || r.fall;
    e.max_tilt_deg = std::max(e.max_tilt_deg, r.tilt * 180 / M_PI);
    e.min_com_height = std::min(e.min_com_height, r.com.z());
    planAt(rec.in, k, r);
    if (rec.have_steps) {
      const lipm::Box& b = rec.schedule.boundsAt(r.t);
      r.bound_min = Eigen::Vector2d(b.x_min, b.y_min);
      r.bound_max = Eigen::Vector2d(b.x_max, b.y_max);
    }
    const msg::PlantState* state = rec.in.stateAt(k);
    if (state != nullptr && static_cast<int>(state->q().size()) == support.numJoints()) {
      const bool supported = support.measure(g, *state, r, e.final_feet);
      if (!r.in_impact && supported) {
        e.min_support_margin = std::min(e.min_support_margin, r.support_margin);
        if (r.support_margin < -edge_tolerance) ++e.ticks_outside_support;
      }
    }
    if (!r.in_impact && r.have_estimate) {
      const double ep = (r.est_com - r.com).norm(), ev = (r.est_vel - r.com_vel).norm();
      sums.com_position += ep * ep;
      sums.com_velocity += ev * ev;
      ++sums.estimates;
      e.max_com_position = std::max(e.max_com_position, ep);
      e.max_com_velocity = std::max(e.max_com_velocity, ev);
    }
    compareCops(r, rec, start_transient, e, sums);
  }
  detectTouchdowns(rec.ticks, e);
  e.rms_com_position = sums.estimates ? std::sqrt(sums.com_position / sums.estimates) : 0;
  e.rms_com_velocity = sums.estimates ? std::sqrt(sums.com_velocity / sums.estimates) : 0;
  e.rms_cop_vs_lipm = sums.cops ? std::sqrt(sums.cop / sums.cops) : 0;
  e.rms_model_cop_vs_lipm = e.model_cop_ticks ? std::sqrt(sums.model_cop / static_cast<double>(e.model_cop_ticks)) : 0;
  if (rec.have_steps) countSteps(rec.steps, e);
  for (auto& [k, r] : rec.ticks)
    if (rec.in.truthAt(k) != nullptr) e.ticks.push_back(r);
  e.final_com_speed = std::sqrt(last->com_velocity().x() * last->com_velocity().x() +
                                last->com_velocity().y() * last->com_velocity().y());
  judge(e, rec.have_steps, cut_short, last->time());
  return e;
}

void plotFig2(const RobotEvaluation& e, const std::string& png, const std::string& title) {
  // Left: the paper's Fig. 2, one motion (walk-wbc's reference) under two models: the CoP of the
  // whole model and the approximation (1). Right: what the robot did, the CoP of the contact forces
  // against the LIPM CoP the MPC planned (model error plus the controller's tracking error).
  plot::Figure fig(1800, 900, 2, 2);
  for (int col = 0; col < 2; ++col) {
    for (int axis = 0; axis < 2; ++axis) {
      const bool lat = axis == 0;
      const int c = lat ? 1 : 0;
      auto& ax = fig.axes(axis, col);
      ax.title = title + (col == 0 ? ": reference motion, whole model vs (1), " : ": robot, contact forces vs MPC plan, ") + (lat ? "lateral (y)" : "sagittal (x)");
      if (col == 0 && e.model_cop_ticks > 0) {
        char max[64];
        std::snprintf(max, sizeof max, ", max difference %.1f cm (uncorrected %.1f cm)",
                      100.0 * (lat ? e.max_model_cop_vs_lipm_y : e.max_model_cop_vs_lipm_x),
                      100.0 * (lat ? e.max_uncorrected_cop_vs_lipm_y : e.max_uncorrected_cop_vs_lipm_x));
        ax.title += max;
      }
      ax.xlabel = "time [s]";
      ax.ylabel = lat ? "y [m]" : "x [m]";
      plot::Series com, a, b, u, lo, hi;
      for (const auto& r : e.ticks) {
        com.x.push_back(r.t);
        com.y.push_back(r.com(c));
        lo.x.push_back(r.t);
        lo.y.push_back(r.bound_min(c));
        hi.x.push_back(r.t);
        hi.y.push_back(r.bound_max(c));
        if (col == 0 && r.have_model_cop) {
          a.x.push_back(r.t);
          a.y.push_back(r.model_lipm_cop(c));
          b.x.push_back(r.t);
          b.y.push_back(r.model_cop(c));
          u.x.push_back(r.t);
          u.y.push_back(r.model_cop_uncorrected(c));
        }
        if (col == 1) {
          if (r.have_plan) {
            a.x.push_back(r.t);
            a.y.push_back(r.lipm_cop(c));
          }
          b.x.push_back(r.t);
          b.y.push_back(r.cop(c));
        }
      }
      com.label = "CoM (multibody, ground truth)";
      com.color = {0.05, 0.2, 0.7};
      com.width_px = 3.5;
      a.label = col == 0 ? "CoP by (1) on the planned CoM" : "CoP (LIPM, MPC plan)";
      a.color = {0.1, 0.6, 0.1};
      a.width_px = 1.0;
      b.label = col == 0 ? "CoP (whole model, reference motion)" : "CoP (contact forces, ground truth)";
      b.color = {0.8, 0.1, 0.1};
      b.width_px = 1.0;
      u.label = "CoP (whole model, without the dynamics filter)";
      u.color = {0.95, 0.6, 0.1};
      u.width_px = 1.0;
      u.dashed = true;
      lo.label = "support (feet)";
      lo.color = hi.color = {0.1, 0.1, 0.1};
      lo.dashed = hi.dashed = true;
      ax.series.push_back(lo);
      ax.series.push_back(hi);
      if (col == 0) ax.series.push_back(u);
      ax.series.push_back(a);
      ax.series.push_back(b);
      ax.series.push_back(com);
    }
  }
  fig.save(png);
}

void writeCsv(const RobotEvaluation& e, const std::string& path) {
  std::ofstream o(path);
  if (!o) throw std::runtime_error("cannot write " + path);
  o << std::setprecision(9)
    << "t,com_x,com_y,com_z,vel_x,vel_y,cop_x,cop_y,lipm_cop_x,lipm_cop_y,lipm_com_x,lipm_com_y,est_x,est_y,est_z,"
       "est_vx,est_vy,est_cop_x,est_cop_y,support_margin,feet_in_contact,in_impact,tilt,fz_l,fz_r,model_cop_x,"
       "model_cop_y,model_lipm_cop_x,model_lipm_cop_y\n";
  for (const auto& r : e.ticks)
    o << r.t << ',' << r.com.x() << ',' << r.com.y() << ',' << r.com.z() << ',' << r.com_vel.x() << ','
      << r.com_vel.y() << ',' << r.cop.x() << ',' << r.cop.y() << ',' << r.lipm_cop.x() << ',' << r.lipm_cop.y() << ','
      << r.lipm_com.x() << ',' << r.lipm_com.y() << ',' << r.est_com.x() << ',' << r.est_com.y() << ','
      << r.est_com.z() << ',' << r.est_vel.x() << ',' << r.est_vel.y() << ',' << r.est_cop.x() << ','
      << r.est_cop.y() << ',' << r.support_margin << ',' << r.feet_in_contact << ',' << r.in_impact << ','
      << r.tilt << ',' << r.fz[0] << ',' << r.fz[1] << ',' << r.model_cop.x() << ',' << r.model_cop.y() << ','
      << r.model_lipm_cop.x() << ',' << r.model_lipm_cop.y() << '\n';
}

}  // namespace walk::sim
