// Benchmarks of the LIPM/MPC core on the canonical walk (issue: foundation).
//   build/bin/walk_lipm_bench
// Each solve is timed on its own; the counters give medians and 99th percentiles in microseconds.
//   QpWalkSequence/N   the QP (15) of every tick of a canonical qp walk, one axis, warm-started,
//                      replayed in order (the problems the closed loop really solved)
//   MpcQpStep/N        the whole qp MPC step, both axes (bounds, rows, two solves)
//   ClosedForm/N       the unconstrained closed form (11) of the same size: N x N gain times the
//                      prediction error, for the ratio
//   PreviewStep/0|1    the preview scheme's step (T = 5 ms, N = 300), both axes; 1: with the
//                      predicted horizon of (11) that walk-mpc publishes
//   PredictionMatrices/N  building Px, Pu of (8)-(9)
//   MpcAdaptiveStep/P  the adaptive scheme's step (default N = 32, T = 0.05 s; up to ~45 candidate timings,
//                      two QPs each), both axes, on the canonical walk with a push of P% (+y) at
//                      2.5 s
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <vector>

#include "common/lipm/mpc.hpp"
#include "common/lipm/prediction.hpp"
#include "common/lipm/preview.hpp"
#include "common/lipm/simulate.hpp"

namespace {

using namespace walk::lipm;
using Clock = std::chrono::steady_clock;

struct Problem {
  Eigen::MatrixXd C;
  Eigen::VectorXd lb, ub;
};

MpcParams qpParams(int N) {
  MpcParams p = MpcParams::defaults(Scheme::Qp);
  p.N = N;
  p.T = N == 16 ? 0.1 : 0.05;
  p.predict_horizon = false;
  return p;
}

// The closed loop of the canonical qp walk with a small push, recording the y-axis problems.
std::vector<Problem> recordWalk(int N, Axis axis) {
  MpcParams p = qpParams(N);
  Mpc mpc(p);
  const SupportSchedule s = makeWalk(WalkParams{});
  mpc.setSchedule(s);
  State x = State::Zero(), y = State::Zero();
  MpcResult out;
  std::vector<Problem> probs;
  for (std::int64_t k = 0; k < 2000; ++k) {
    if (k == 500) y(1) += 0.01 * std::sqrt(2 * 9.81 * 0.5);
    mpc.step(k, x, y, out);
    probs.push_back({mpc.lastC(axis), mpc.lastLb(axis), mpc.lastUb(axis)});
    x = integrate(x, out.jerk_x, p.control_period);
    y = integrate(y, out.jerk_y, p.control_period);
  }
  return probs;
}

void report(benchmark::State& state, std::vector<double>& us) {
  std::sort(us.begin(), us.end());
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[static_cast<std::size_t>(0.99 * static_cast<double>(us.size() - 1))];
  state.counters["max_us"] = us.back();
}

void QpWalkSequence(benchmark::State& state, Axis axis) {
  const int N = static_cast<int>(state.range(0));
  const auto probs = recordWalk(N, axis);
  walk::qp::Settings settings;
  settings.check_matrix = false;  // as the MPC runs it: its tables are checked at setup
  walk::qp::DenseQp qp(N, static_cast<int>(probs[0].C.rows()), settings);
  qp.setHessian(Eigen::MatrixXd::Identity(N, N));
  const Eigen::VectorXd g = Eigen::VectorXd::Zero(N);
  std::vector<double> us;
  us.reserve(probs.size() * 4);
  double iters = 0, solves = 0;
  for (auto _ : state) {
    for (const auto& pr : probs) {
      const auto t0 = Clock::now();
      const auto st = qp.solve(g, pr.C, pr.lb, pr.ub);
      const auto t1 = Clock::now();
      benchmark::DoNotOptimize(st);
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      iters += qp.info().iterations;
      solves += 1;
    }
  }
  report(state, us);
  state.counters["iterations"] = iters / solves;
  state.counters["rows"] = static_cast<double>(probs[0].C.rows());
  state.SetItemsProcessed(static_cast<std::int64_t>(solves));
}
void QpWalkSequenceY(benchmark::State& s) { QpWalkSequence(s, Axis::Y); }
void QpWalkSequenceX(benchmark::State& s) { QpWalkSequence(s, Axis::X); }
BENCHMARK(QpWalkSequenceY)->Arg(16)->Arg(30)->Iterations(5)->Unit(benchmark::kMillisecond);
BENCHMARK(QpWalkSequenceX)->Arg(16)->Arg(30)->Iterations(5)->Unit(benchmark::kMillisecond);

void MpcQpStep(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const MpcParams p = qpParams(N);
  std::vector<double> us;
  for (auto _ : state) {
    Mpc mpc(p);
    mpc.setSchedule(makeWalk(WalkParams{}));
    State x = State::Zero(), y = State::Zero();
    MpcResult out;
    for (std::int64_t k = 0; k < 2000; ++k) {
      const auto t0 = Clock::now();
      mpc.step(k, x, y, out);
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      x = integrate(x, out.jerk_x, p.control_period);
      y = integrate(y, out.jerk_y, p.control_period);
    }
  }
  report(state, us);
}
BENCHMARK(MpcQpStep)->Arg(16)->Arg(30)->Iterations(3)->Unit(benchmark::kMillisecond);

void ClosedForm(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  PreviewGains g(LipmParams{}, PreviewParams{1.6 / N, N, 1e-6});
  Eigen::VectorXd zref = Eigen::VectorXd::LinSpaced(N, -0.1, 0.1), e(N), X(N);
  State x(0.01, 0.1, 0.2);
  std::vector<double> us;
  for (auto _ : state) {
    for (int k = 0; k < 2000; ++k) {
      const auto t0 = Clock::now();
      e.noalias() = g.Px() * x;
      e -= zref;
      X.noalias() = -g.K() * e;
      benchmark::DoNotOptimize(X.data());
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      x(0) += 1e-6;
    }
  }
  report(state, us);
}
BENCHMARK(ClosedForm)->Arg(16)->Arg(30)->Iterations(5)->Unit(benchmark::kMillisecond);

void PreviewStep(benchmark::State& state) {
  MpcParams p = MpcParams::defaults(Scheme::Preview);
  p.predict_horizon = state.range(0) != 0;
  std::vector<double> us;
  for (auto _ : state) {
    Mpc mpc(p);
    mpc.setSchedule(makeWalk(WalkParams{}));
    State x = State::Zero(), y = State::Zero();
    MpcResult out;
    for (std::int64_t k = 0; k < 2000; ++k) {
      const auto t0 = Clock::now();
      mpc.step(k, x, y, out);
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      x = integrate(x, out.jerk_x, p.control_period);
      y = integrate(y, out.jerk_y, p.control_period);
    }
  }
  report(state, us);
}
BENCHMARK(PreviewStep)->Arg(0)->Arg(1)->Iterations(3)->Unit(benchmark::kMillisecond);

void PredictionMatrices(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  Eigen::MatrixXd Px(N, 3), Pu(N, N);
  std::vector<double> us;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    predictionMatrices(LipmParams{}, N, 0.005, 1.6 / N, Px, Pu);
    benchmark::DoNotOptimize(Pu.data());
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  report(state, us);
}
// A 2000-tick pushed walk (push of state.range(0) % at tick 500) on the adaptive scheme with
// parameters p: the time of every MPC step.
void runAdaptiveWalk(benchmark::State& state, MpcParams p) {
  p.predict_horizon = false;
  const double dv = 0.01 * static_cast<double>(state.range(0)) * std::sqrt(2 * 9.81 * 0.5);
  std::vector<double> us;
  for (auto _ : state) {
    Mpc mpc(p);
    mpc.setSchedule(makeWalk(WalkParams{}));
    State x = State::Zero(), y = State::Zero();
    MpcResult out;
    for (std::int64_t k = 0; k < 2000; ++k) {
      if (k == 500) y(1) += dv;
      const auto t0 = Clock::now();
      mpc.step(k, x, y, out);
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      x = integrate(x, out.jerk_x, p.control_period);
      y = integrate(y, out.jerk_y, p.control_period);
    }
  }
  report(state, us);
}
void MpcAdaptiveStep(benchmark::State& state) { runAdaptiveWalk(state, MpcParams::defaults(Scheme::Adaptive)); }
BENCHMARK(MpcAdaptiveStep)->Arg(0)->Arg(15)->Iterations(1)->Unit(benchmark::kMillisecond);

// The same on the qp scheme's grid (N = 16, T = 0.1 s).
void MpcAdaptiveStepCoarse(benchmark::State& state) {
  MpcParams p = MpcParams::defaults(Scheme::Adaptive);
  p.N = 16;
  p.T = 0.1;
  runAdaptiveWalk(state, p);
}
BENCHMARK(MpcAdaptiveStepCoarse)->Arg(0)->Arg(15)->Iterations(1)->Unit(benchmark::kMillisecond);

BENCHMARK(PredictionMatrices)->Arg(16)->Arg(30)->Arg(300)->Iterations(200);

}  // namespace

BENCHMARK_MAIN();
