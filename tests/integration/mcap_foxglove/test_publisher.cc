// Publishes known samples of several topic types (and a foreign type) once a reader matches,
// and writes what it published as JSON lines, for the MCAP/Foxglove decoding test.
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/dds/msg_json.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/raw.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/writer.hpp"

namespace {

using namespace std::chrono_literals;
namespace dds = walk::dds;
namespace m = walk::msg;

m::Vec3 vec(double x, double y, double z) {
  m::Vec3 v;
  v.x(x);
  v.y(y);
  v.z(z);
  return v;
}

m::PlantState plantState(int i) {
  m::PlantState s;
  s.tick(static_cast<std::uint64_t>(1000 + i));
  s.time(0.001 * (1000 + i));
  for (int j = 0; j < 6; ++j) {
    s.joint_names().push_back("leg_" + std::to_string(j));
    s.q().push_back(std::sin(0.1 * i + j));
    s.qd().push_back(-0.5 * i + 0.125 * j);
  }
  s.imu_orientation().w(std::cos(0.01 * i));
  s.imu_orientation().z(std::sin(0.01 * i));
  s.imu_angular_velocity(vec(0.1, -0.2, 0.3 * i));
  s.imu_linear_acceleration(vec(0.0, 0.0, 9.81));
  s.ankle_left().force(vec(1.5, -2.5, 290.0 + i));
  s.ankle_right().torque(vec(-0.25, 0.5, 1e-3 * i));
  s.ankle_left_position(vec(0.0, 0.1, -0.7));
  s.ankle_right_position(vec(0.0, -0.1, -0.7));
  return s;
}

m::GroundTruth groundTruth(int i) {
  m::GroundTruth g;
  g.tick(static_cast<std::uint64_t>(1000 + i));
  g.time(0.001 * (1000 + i));
  g.com_position(vec(0.01 * i, 0.02 * std::sin(i), 0.8));
  g.cop(vec(0.005 * i, -0.01, 0.0));
  g.normal_force(568.98);
  g.fall(i % 7 == 3);
  g.trunk_tilt(0.001 * i);
  return g;
}

m::ComPlan comPlan(int i) {
  m::ComPlan p;
  p.tick(static_cast<std::uint64_t>(1000 + 5 * i));
  p.time(1.0 + 0.005 * i);
  p.scheme(i % 2 ? "qp" : "preview");
  p.status("solved");
  p.solve_time_us(12.5 + i);
  p.iterations(3 + i % 4);
  p.active_constraints(i % 3);
  p.jerk(vec(0.1 * i, -0.2 * i, 0.0));
  p.next_com_position(vec(0.001 * i, 0.05, 0.8));
  p.control_period(0.005);
  for (int k = 0; k < 16; ++k) {
    m::HorizonSample h;
    h.t(p.time() + 0.005 * k);
    h.com_position(vec(0.001 * (i + k), 0.05 * std::cos(k), 0.8));
    h.cop_x(0.001 * k);
    h.cop_y(-0.002 * k);
    p.horizon().push_back(h);
  }
  return p;
}

m::FootstepPlan footstepPlan(int i) {
  m::FootstepPlan p;
  p.tick(static_cast<std::uint64_t>(i));
  p.plan_id(static_cast<std::uint32_t>(100 + i));
  p.foot_length(0.24);
  p.foot_width(0.14);
  p.initial_left(vec(0.0, 0.1, 0.0));
  p.initial_right(vec(0.0, -0.1, 0.0));
  for (int k = 0; k < 6; ++k) {
    m::Footstep f;
    f.side(k % 2 ? m::SIDE_RIGHT : m::SIDE_LEFT);
    f.position(vec(0.2 * (k + 1), k % 2 ? -0.1 : 0.1, 0.0));
    f.liftoff_time(2.5 + 0.8 * k);
    f.touchdown_time(3.2 + 0.8 * k);
    p.footsteps().push_back(f);
    m::SupportPhase ph;
    ph.t_start(2.5 + 0.8 * k);
    ph.t_end(3.2 + 0.8 * k);
    ph.stance(k % 2);
    ph.y_min(-0.17 + i * 1e-3);
    ph.y_max(0.03);
    p.phases().push_back(ph);
  }
  return p;
}

m::JointCommand jointCommand(int i) {
  m::JointCommand c;
  c.tick(static_cast<std::uint64_t>(1000 + i));
  c.time(0.001 * (1000 + i));
  c.joint_names({"a", "b"});
  c.q_ref({0.5 * i, -0.25});
  c.qd_ref({0.0, 1.0 / 3.0});
  c.tau_ff({10.0, -20.0 + i});
  c.hold(i == 0);
  return c;
}

m::WbcDiagnostics wbcDiagnostics(int i) {
  m::WbcDiagnostics d;
  d.tick(static_cast<std::uint64_t>(1000 + i));
  d.time(0.001 * (1000 + i));
  d.model_cop(vec(0.01 * i, -0.02, 0.0));
  d.model_lipm_cop(vec(0.011 * i, -0.021, 0.0));
  d.model_cop_uncorrected(vec(0.012 * i, -0.022, 0.0));
  d.com_correction(vec(-0.001 * i, 0.002, 0.0));
  return d;
}

m::WalkCommand walkCommand(int i) {
  m::WalkCommand c;
  c.id(static_cast<std::uint32_t>(i + 1));
  c.start(i % 2 == 0);
  c.steps(6);
  c.step_length(0.2);
  c.step_width(0.2);
  c.single_support(0.7);
  c.double_support(0.1);
  c.start_time(2.5);
  c.end_time(10.0);
  c.first_side(m::SIDE_RIGHT);
  return c;
}

template <class T>
bool publish(dds::Writer<T>& w, const T& sample, std::ofstream& out) {
  if (!w.write(sample) || !w.waitForAcknowledgments(5s)) return false;
  out << nlohmann::json{{"topic", w.topicName()}, {"type", dds::MsgType<T>::kName}, {"value", sample}}.dump()
      << "\n";
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"test publisher for the MCAP decoding test"};
  int domain = 0;
  int count = 20;
  std::string json_path;
  double wait = 15.0;
  double stream_s = 0.0;
  app.add_option("--domain", domain)->required();
  app.add_option("--stream", stream_s, "only publish plant/state at 1 kHz for this many seconds");
  app.add_option("--count", count)->check(CLI::Range(1, 10000));
  app.add_option("--json", json_path)->required();
  app.add_option("--wait", wait);
  CLI11_PARSE(app, argc, argv);
  try {
    dds::Participant p("mcap-test-publisher", domain);
    const auto timeout = std::chrono::milliseconds(static_cast<long long>(wait * 1000));
    if (stream_s > 0.0) {
      dds::Writer<m::PlantState> w(p, dds::topics::kPlantState);
      if (!w.waitForMatched(1, timeout)) {
        std::cerr << "test publisher: no reader matched within " << wait << " s\n";
        return 2;
      }
      const int n = static_cast<int>(stream_s * 1000.0);
      auto next = std::chrono::steady_clock::now();
      for (int i = 0; i < n; ++i) {
        next += std::chrono::milliseconds(1);
        if (!w.write(plantState(i))) return 1;
        std::this_thread::sleep_until(next);
      }
      std::ofstream(json_path) << nlohmann::json{{"published", n}}.dump() << "\n";
      return 0;
    }
    dds::Writer<m::PlantState> ws(p, dds::topics::kPlantState);
    dds::Writer<m::GroundTruth> wg(p, dds::topics::kGroundTruth);
    dds::Writer<m::ComPlan> wc(p, dds::topics::kComPlan);
    dds::Writer<m::FootstepPlan> wf(p, dds::topics::kFootstepPlan);
    dds::Writer<m::JointCommand> wj(p, dds::topics::kJointCommand);
    dds::Writer<m::WbcDiagnostics> wd(p, dds::topics::kWbcDiagnostics);
    dds::Writer<m::WalkCommand> ww(p, dds::topics::kWalkCommand);
    dds::RawWriter wr(p, "foreign/blob", "foreign::pkg::Blob");
    if (!ws.waitForMatched(1, timeout) || !wg.waitForMatched(1, timeout) || !wc.waitForMatched(1, timeout) ||
        !wf.waitForMatched(1, timeout) || !wj.waitForMatched(1, timeout) || !wd.waitForMatched(1, timeout) ||
        !ww.waitForMatched(1, timeout) ||
        !wr.waitForMatched(1, timeout)) {
      std::cerr << "test publisher: no reader matched within " << wait << " s\n";
      return 2;
    }
    std::ofstream out(json_path);
    bool ok = true;
    for (int i = 0; i < count && ok; ++i) {
      ok = publish(ws, plantState(i), out) && publish(wg, groundTruth(i), out) && publish(wc, comPlan(i), out) &&
           publish(wf, footstepPlan(i), out) && publish(wj, jointCommand(i), out) &&
           publish(wd, wbcDiagnostics(i), out) && publish(ww, walkCommand(i), out);
      std::vector<std::uint8_t> blob = {0, 1, 0, 0, static_cast<std::uint8_t>(i), 0, 0, 0, 0xde, 0xad, 0xbe, 0xef};
      ok = ok && wr.write(blob) && wr.waitForAcknowledgments(5s);
      std::string hex;
      for (auto b : blob) {
        static const char* d = "0123456789abcdef";
        hex += d[b >> 4];
        hex += d[b & 15];
      }
      out << nlohmann::json{{"topic", "foreign/blob"}, {"type", "foreign::pkg::Blob"}, {"hex", hex}}.dump() << "\n";
    }
    if (!ok) {
      std::cerr << "test publisher: a write was not acknowledged\n";
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "test publisher: " << e.what() << "\n";
    return 1;
  }
}
