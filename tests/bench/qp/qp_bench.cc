// Warm-started DenseQp on slowly varying problem sequences against the unconstrained closed form
// x = -H^-1 g of the same size. Each benchmark iteration is one solve of the next problem; every
// solve is timed on its own so that the median and the 99th percentile can be reported.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "common/qp/dense_qp.hpp"
#include "common/qp/test/qp_test_problems.hpp"

namespace {

using walk::qp::DenseQp;
using walk::qp::Status;
using walk::qp::testing::Problem;

// Ticks per period of the drift; kSteps must be a multiple.
constexpr int kPeriod = 250;
constexpr int kSteps = 2000;

// A periodic sequence of `steps` problems: g and the feasible point x_f move along smooth
// closed curves, so consecutive problems differ a little and the sequence wraps smoothly.
struct Sequence {
  Eigen::MatrixXd H;
  Eigen::MatrixXd C;
  std::vector<Eigen::VectorXd> g, lb, ub;
};

Sequence makeSequence(int n, int m, int steps, unsigned seed) {
  std::mt19937 rng(seed);
  const Problem base = walk::qp::testing::randomFeasibleProblem(n, m, 0, rng, 0.3, 3.0);
  const Eigen::VectorXd g1 = walk::qp::testing::randomVector(n, rng);
  const Eigen::VectorXd g2 = walk::qp::testing::randomVector(n, rng);
  const Eigen::VectorXd x1 = 0.2 * walk::qp::testing::randomVector(n, rng);
  const Eigen::VectorXd x2 = 0.2 * walk::qp::testing::randomVector(n, rng);
  Sequence s;
  s.H = base.H;
  s.C = base.C;
  for (int k = 0; k < steps; ++k) {
    const double a = 2.0 * M_PI * k / kPeriod;
    s.g.push_back(base.g + 0.3 * (std::cos(a) * g1 + std::sin(a) * g2));
    const Eigen::VectorXd shift = base.C * (std::sin(a) * x1 + std::sin(2.0 * a) * x2);
    s.lb.push_back(base.lb + shift);
    s.ub.push_back(base.ub + shift);
  }
  return s;
}

// The closed loop of a LIPM MPC (one axis, jerk inputs, N samples of period T, CoP bounds
// swaying, two lateral pushes), replayed tick by tick: the QP sequence the MPC service sees.
Sequence makeLipmSequence(int N, int steps) {
  const double T = 1.5 / N;
  const walk::qp::testing::LipmQp mpc(N, T);
  Sequence s;
  s.H = mpc.H;
  s.C = mpc.Pzu;
  DenseQp qp(N, N);
  qp.setHessian(mpc.H);
  Eigen::Vector3d x(0.0, 0.0, 0.0);
  const double dt = 0.005;
  for (int k = 0; k < steps; ++k) {
    if (k % 400 == 100) x[1] += 0.15;
    if (k % 400 == 300) x[1] -= 0.15;
    Eigen::VectorXd lb, ub;
    const Eigen::VectorXd g = mpc.gradient(x);
    mpc.bounds(x, k * dt, 0.03, 0.2, 1.4, lb, ub);
    qp.solve(g, s.C, lb, ub);
    s.g.push_back(g);
    s.lb.push_back(lb);
    s.ub.push_back(ub);
    const double u = qp.x()[0];
    x = Eigen::Vector3d(x[0] + dt * x[1] + dt * dt / 2 * x[2] + dt * dt * dt / 6 * u,
                        x[1] + dt * x[2] + dt * dt / 2 * u, x[2] + dt * u);
  }
  return s;
}

Sequence makeSequenceOfKind(int n, int m, int kind) {
  return kind == 0 ? makeSequence(n, m, kSteps, 42u + static_cast<unsigned>(n))
                   : makeLipmSequence(n, kSteps);
}

std::string key(const char* solver, int n, int kind) {
  return std::string(solver) + (kind == 0 ? " random" : " lipm") + " n" + std::to_string(n);
}

std::map<std::string, std::vector<double>>& samples() {
  static std::map<std::string, std::vector<double>> s;
  return s;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::min<double>(v.size() - 1, q * (v.size() - 1) + 0.5));
  return v[i];
}


void runDenseQp(benchmark::State& state, bool warm) {
  const int n = static_cast<int>(state.range(0));
  const int m = static_cast<int>(state.range(1));
  const int kind = static_cast<int>(state.range(2));
  const Sequence s = makeSequenceOfKind(n, m, kind);
  walk::qp::Settings settings;
  settings.warm_start = warm;
  DenseQp qp(n, m, settings);
  qp.setHessian(s.H);
  for (int k = 0; k < kSteps; ++k) qp.solve(s.g[k], s.C, s.lb[k], s.ub[k]);  // warm up
  std::vector<double>& t = samples()[key(warm ? "qp" : "qp cold", n, kind)];
  t.clear();
  t.reserve(static_cast<std::size_t>(state.max_iterations));
  long iterations = 0;
  long active = 0;
  long failures = 0;
  std::size_t k = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const Status st = qp.solve(s.g[k], s.C, s.lb[k], s.ub[k]);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(qp.x().data());
    t.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    iterations += qp.info().iterations;
    active += qp.info().active_constraints;
    failures += st == Status::Solved ? 0 : 1;
    k = (k + 1) % kSteps;
  }
  const double count = static_cast<double>(state.iterations());
  state.counters["median_us"] = percentile(t, 0.5);
  state.counters["p99_us"] = percentile(t, 0.99);
  state.counters["qp_iter"] = static_cast<double>(iterations) / count;
  state.counters["active"] = static_cast<double>(active) / count;
  state.counters["failures"] = static_cast<double>(failures);
}

void BM_DenseQpWarm(benchmark::State& state) { runDenseQp(state, true); }
void BM_DenseQpCold(benchmark::State& state) { runDenseQp(state, false); }

void BM_ClosedForm(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int m = static_cast<int>(state.range(1));
  const int kind = static_cast<int>(state.range(2));
  const Sequence s = makeSequenceOfKind(n, m, kind);
  const Eigen::LLT<Eigen::MatrixXd> llt(s.H);
  Eigen::VectorXd x(n);
  std::vector<double>& t = samples()[key("closed", n, kind)];
  t.clear();
  t.reserve(static_cast<std::size_t>(state.max_iterations));
  std::size_t k = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    x = -s.g[k];
    llt.solveInPlace(x);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(x.data());
    t.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    k = (k + 1) % kSteps;
  }
  state.counters["median_us"] = percentile(t, 0.5);
  state.counters["p99_us"] = percentile(t, 0.99);
}

// Args: n, m, sequence (0: random dense C, m = 3n; 1: LIPM MPC, m = n).
BENCHMARK(BM_DenseQpWarm)
    ->Args({16, 48, 0})
    ->Args({30, 90, 0})
    ->Args({16, 16, 1})
    ->Args({30, 30, 1})
    ->Iterations(20000);
BENCHMARK(BM_DenseQpCold)
    ->Args({16, 48, 0})
    ->Args({30, 90, 0})
    ->Args({16, 16, 1})
    ->Args({30, 30, 1})
    ->Iterations(20000);
BENCHMARK(BM_ClosedForm)
    ->Args({16, 48, 0})
    ->Args({30, 90, 0})
    ->Args({16, 16, 1})
    ->Args({30, 30, 1})
    ->Iterations(20000);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::printf("\n%-10s %-4s %-14s %10s %10s %13s %10s\n", "sequence", "n", "solver",
              "median_us", "p99_us", "median_ratio", "p99_ratio");
  for (const int kind : {0, 1}) {
    for (const int n : {16, 30}) {
      const auto qp = samples().find(key("qp", n, kind));
      const auto qc = samples().find(key("qp cold", n, kind));
      const auto cf = samples().find(key("closed", n, kind));
      if (qp == samples().end() || cf == samples().end()) continue;
      const double qm = percentile(qp->second, 0.5);
      const double q99 = percentile(qp->second, 0.99);
      const double cm = percentile(cf->second, 0.5);
      const double c99 = percentile(cf->second, 0.99);
      const char* name = kind == 0 ? "random" : "lipm";
      std::printf("%-10s %-4d %-14s %10.3f %10.3f %13s %10s\n", name, n, "closed form", cm, c99,
                  "1", "1");
      std::printf("%-10s %-4d %-14s %10.3f %10.3f %13.1f %10.1f\n", name, n, "DenseQp warm", qm,
                  q99, qm / cm, q99 / c99);
      if (qc != samples().end()) {
        const double km = percentile(qc->second, 0.5);
        const double k99 = percentile(qc->second, 0.99);
        std::printf("%-10s %-4d %-14s %10.3f %10.3f %13.1f %10.1f\n", name, n, "DenseQp cold", km,
                    k99, km / cm, k99 / c99);
      }
    }
  }
  return 0;
}
