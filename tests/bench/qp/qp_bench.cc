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

#include "qp/dense_qp.hpp"
#include "qp_test_problems.hpp"

namespace {

using walk::qp::DenseQp;
using walk::qp::Status;
using walk::qp::testing::Problem;

// Ticks per period of the drift; `steps` must be a multiple.
constexpr int kPeriod = 250;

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

std::map<std::string, std::vector<double>>& samples() {
  static std::map<std::string, std::vector<double>> s;
  return s;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::min<double>(v.size() - 1, q * (v.size() - 1) + 0.5));
  return v[i];
}

constexpr int kSteps = 2000;

void BM_DenseQpWarm(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int m = static_cast<int>(state.range(1));
  const Sequence s = makeSequence(n, m, kSteps, 42u + static_cast<unsigned>(n));
  DenseQp qp(n, m);
  qp.setHessian(s.H);
  for (int k = 0; k < kSteps; ++k) qp.solve(s.g[k], s.C, s.lb[k], s.ub[k]);  // warm up
  std::vector<double>& t = samples()["qp_n" + std::to_string(n)];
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

void BM_ClosedForm(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int m = static_cast<int>(state.range(1));
  const Sequence s = makeSequence(n, m, kSteps, 42u + static_cast<unsigned>(n));
  const Eigen::LLT<Eigen::MatrixXd> llt(s.H);
  Eigen::VectorXd x(n);
  std::vector<double>& t = samples()["closed_n" + std::to_string(n)];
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

BENCHMARK(BM_DenseQpWarm)->Args({16, 48})->Args({30, 90})->Iterations(20000);
BENCHMARK(BM_ClosedForm)->Args({16, 48})->Args({30, 90})->Iterations(20000);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::printf("\n%-6s %-18s %12s %12s %14s %14s\n", "n", "solver", "median_us", "p99_us",
              "median_ratio", "p99_ratio");
  for (const int n : {16, 30}) {
    const auto qp = samples().find("qp_n" + std::to_string(n));
    const auto cf = samples().find("closed_n" + std::to_string(n));
    if (qp == samples().end() || cf == samples().end()) continue;
    const double qm = percentile(qp->second, 0.5);
    const double q99 = percentile(qp->second, 0.99);
    const double cm = percentile(cf->second, 0.5);
    const double c99 = percentile(cf->second, 0.99);
    std::printf("%-6d %-18s %12.3f %12.3f %14s %14s\n", n, "closed form", cm, c99, "1", "1");
    std::printf("%-6d %-18s %12.3f %12.3f %14.1f %14.1f\n", n, "DenseQp warm", qm, q99, qm / cm,
                q99 / c99);
  }
  return 0;
}
