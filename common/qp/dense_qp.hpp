#pragma once

#include <Eigen/Dense>

#include <cstdint>
#include <vector>

// Dense strictly convex QP with two-sided general constraints, solved by a dual active-set
// method (Goldfarb-Idnani) with warm start. Used for the constrained MPC QP (15) of the paper:
//
//   minimize    1/2 x' H x + g' x
//   subject to  lb <= C x <= ub
//
// with H symmetric positive definite (n x n), C (m x n). lb_i may be -inf, ub_i may be +inf,
// lb_i == ub_i makes row i an equality.
//
// Method: H = L L' is factored once in setHessian(). The working set N (at most n linearly
// independent rows of C, each signed by the bound that is tight) is kept as J = L^-T Q and an
// upper triangular R with J' N = [R; 0]; adding or removing a row updates J and R with Givens
// rotations, O(n^2), never a refactorization. Each iteration adds the most violated row through
// a primal-dual step, dropping rows whose multipliers would change sign (Goldfarb-Idnani 1983).
// A warm start begins from the previous working set, re-validated: rows whose bound became
// infinite or that are now linearly dependent are dropped, then the most negative multiplier
// is dropped until all have the right sign. Its factorization is reused as is when those rows of
// C did not change, so an unchanged working set costs about two m x n products.
namespace walk::qp {

struct Settings {
  // Upper bound on working-set changes (constraint additions plus removals) in one solve.
  int max_iterations = 1000;
  // Accepted constraint violation, absolute, in the units of C x: row i counts as satisfied
  // when lb_i - primal_tolerance <= (C x)_i <= ub_i + primal_tolerance.
  double primal_tolerance = 1e-10;
  // Multiplier sign tolerance: a warm-started working-set multiplier of the wrong sign by more
  // than this is dropped before iterating.
  double dual_tolerance = 1e-10;
  // A constraint whose normal, in the metric of H^-1, has a component orthogonal to the working
  // set smaller than this fraction of its norm is treated as linearly dependent on it.
  double linear_dependence_tolerance = 1e-10;
  // Check C for NaN/inf on every solve. A caller whose C comes from tables it validated at
  // setup (the MPC) may turn this off; g, lb and ub are always checked.
  bool check_matrix = true;
  // Start from the previous solve's working set (re-validated) instead of the unconstrained
  // minimum.
  bool warm_start = true;
  // A warm start reuses the previous working-set factorization when the working-set rows of C
  // are unchanged; after this many consecutive reuses it is rebuilt from the Cholesky factor to
  // stop rounding drift.
  int refactorization_period = 1000;
};

enum class Status { Solved, Infeasible, MaxIterations, InvalidInput, NotSetUp };

// Never null; a static string.
const char* to_string(Status s);

// Which bound of a row is in the working set.
enum class Bound : std::int8_t { Lower, Upper, Equality };

struct ActiveConstraint {
  int row;
  Bound bound;
};

struct Info {
  Status status = Status::NotSetUp;
  // Working-set changes (additions and removals, including warm-start removals).
  int iterations = 0;
  // Rows in the final working set.
  int active_constraints = 0;
  // max_i of the violation of lb_i <= (C x)_i <= ub_i (0 when feasible), units of C x.
  double primal_residual = 0.0;
  // || H x + g + C' lambda ||_inf.
  double dual_residual = 0.0;
  // max_i |lambda_i| * |distance of (C x)_i to the bound lambda_i refers to|.
  double complementarity = 0.0;
  // Wall time of solve(), microseconds.
  double solve_time_us = 0.0;
  // True when the solve started from a non-empty previous working set.
  bool warm_started = false;
};

class DenseQp {
 public:
  // Setup-only. n >= 1 variables, m >= 0 constraint rows. Throws std::invalid_argument naming
  // the bad size. All workspace is allocated here.
  DenseQp(int n, int m, Settings settings = {});

  // Setup-only. Stores H and its Cholesky factor. Throws std::invalid_argument if H is not
  // n x n, not finite, not symmetric (relative 1e-12) or not positive definite. Clears the warm
  // start.
  void setHessian(const Eigen::MatrixXd& H);

  // Real-time safe: no allocation, never throws. g: n, C: m x n, lb, ub: m. Returns
  // InvalidInput for NaN or inf in g or C, NaN in lb/ub, lb_i = +inf, ub_i = -inf, lb_i > ub_i
  // or a size mismatch (the previous solution and working set are then left untouched);
  // NotSetUp before setHessian(). On Infeasible or MaxIterations, x() holds the last iterate.
  // Pass C as an Eigen::MatrixXd (or a contiguous block) so that the Ref needs no copy.
  Status solve(const Eigen::Ref<const Eigen::VectorXd>& g,
               const Eigen::Ref<const Eigen::MatrixXd>& C,
               const Eigen::Ref<const Eigen::VectorXd>& lb,
               const Eigen::Ref<const Eigen::VectorXd>& ub);

  // Real-time safe. Solution of the last solve (size n).
  const Eigen::VectorXd& x() const { return x_; }

  // Real-time safe. One multiplier per row (size m) with the KKT convention
  //   H x + g + C' lambda = 0,
  // lambda_i >= 0 when the upper bound of row i is active, lambda_i <= 0 when the lower bound is
  // active, lambda_i = 0 when row i is inactive; any sign for an equality row.
  const Eigen::VectorXd& lambda() const { return lambda_; }

  // Real-time safe.
  const Info& info() const { return info_; }

  // Real-time safe. Forget the working set: the next solve starts cold.
  void resetWarmStart();

  // Real-time safe. The working set of the last solve: k in [0, activeSetSize()); an
  // out-of-range k gives {-1, Bound::Lower}.
  int activeSetSize() const { return q_; }
  ActiveConstraint activeConstraint(int k) const;

  int numVariables() const { return n_; }
  int numConstraints() const { return m_; }
  const Settings& settings() const { return settings_; }

 private:
  bool validInput(const Eigen::Ref<const Eigen::VectorXd>& g,
                  const Eigen::Ref<const Eigen::MatrixXd>& C,
                  const Eigen::Ref<const Eigen::VectorXd>& lb,
                  const Eigen::Ref<const Eigen::VectorXd>& ub) const;
  // Loads sign * C.row(row) into np_.
  void loadNormal(const Eigen::Ref<const Eigen::MatrixXd>& C, int row, int sign);
  // Adds np_ (with d_ = J' np_ already computed) to the working set if it is independent of
  // it; returns false otherwise.
  bool addConstraint(int row, int sign, bool equality, double b, double u);
  // Removes working-set entry k from J_, R_ and the bookkeeping arrays.
  void removeFromWorkingSet(int k);
  // Working set as equalities: x_ and u_ from J_, R_, b_.
  void equalityConstrainedSolution(const Eigen::Ref<const Eigen::VectorXd>& g);
  void prepareWarmStart(const Eigen::Ref<const Eigen::MatrixXd>& C,
                        const Eigen::Ref<const Eigen::VectorXd>& lb,
                        const Eigen::Ref<const Eigen::VectorXd>& ub);
  // Needs Cx_ == C x_.
  void finishResiduals(const Eigen::Ref<const Eigen::VectorXd>& g,
                       const Eigen::Ref<const Eigen::MatrixXd>& C,
                       const Eigen::Ref<const Eigen::VectorXd>& lb,
                       const Eigen::Ref<const Eigen::VectorXd>& ub);

  int n_;
  int m_;
  Settings settings_;
  bool hessian_set_ = false;

  Eigen::MatrixXd H_;
  Eigen::MatrixXd J0_;  // L^-T with H = L L'
  // J = L^-T Q and upper triangular R with J' N = [R; 0] for the working-set normals N.
  Eigen::MatrixXd J_;
  Eigen::MatrixXd R_;
  Eigen::MatrixXd N_;   // working-set normals (column k), kept to detect a changed C
  Eigen::VectorXd b_;   // working-set right-hand sides: N' x >= b
  Eigen::VectorXd u_;   // working-set multipliers (>= 0 for inequalities)
  Eigen::VectorXd x_;
  Eigen::VectorXd lambda_;
  Eigen::VectorXd Cx_;
  Eigen::VectorXd np_;
  Eigen::VectorXd d_;
  Eigen::VectorXd z_;
  Eigen::VectorXd r_;
  Eigen::VectorXd w_;
  Eigen::VectorXd v_;
  Eigen::VectorXd res_;

  std::vector<int> rows_;           // working-set row indices
  std::vector<std::int8_t> signs_;  // +1: lower bound (c'x >= lb), -1: upper (-c'x >= -ub)
  std::vector<char> equality_;      // row is an equality (never dropped)
  std::vector<std::int8_t> row_state_;  // per row: 0 inactive, else the working-set sign
  // Warm-start candidates copied from the previous working set.
  std::vector<int> cand_rows_;
  std::vector<std::int8_t> cand_signs_;

  int q_ = 0;
  bool factorization_valid_ = false;
  bool warm_valid_ = true;
  int reuse_count_ = 0;
  Info info_;
};

}  // namespace walk::qp
