/// Flexible GMRES (solvers/fgmres.hpp) against facts of the method:
/// - finite termination: without restarts, GMRES on an n x n system reaches the exact solution
///   (residual at round-off) in at most n iterations (Saad, Iterative Methods, Prop. 6.10);
/// - on a non-symmetric convection-diffusion matrix with ILU(0) it reaches 1e-10 and the
///   solution matches UMFPACK's, and the true residual ||b - A x|| is the one it reported (the
///   Givens residual equals the true one in exact arithmetic);
/// - with a short restart it still converges (more iterations);
/// - flexible: a preconditioner that changes from iteration to iteration (alternately ILU(0)
///   and Jacobi) still gives the right solution, because the preconditioned vectors are kept.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "linalg/vector_ops.hpp"
#include "solvers/fgmres.hpp"
#include "solvers/ilu0.hpp"
#include "solvers/jacobi.hpp"
#include "solvers/umfpack_solver.hpp"
#include "unit/solvers/fd_problems.hpp"

namespace {

namespace la = tumble::linalg;
namespace sv = tumble::solvers;
using la::Vector;

struct Space {
  static double dot(const Vector& a, const Vector& b) { return la::dot(a, b); }
  static void axpy(double a, const Vector& x, Vector& y) { la::axpy(a, x, y); }
  static void scale(Vector& x, double a) { la::scale(x, a); }
  static void copy(const Vector& from, Vector& to) {
    to.resize(from.size());
    la::copy(from, to);
  }
  static void zero_like(const Vector& ref, Vector& out) { out.assign(ref.size(), 0.0); }
};

Vector random_vector(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vector v(n);
  for (auto& x : v) x = u(rng);
  return v;
}

double residual(const la::CsrMatrix& a, const Vector& x, const Vector& b) {
  Vector r = b;
  a.apply(x, r, -1.0, 1.0);
  return la::norm2(r);
}

sv::ConvergenceMonitor monitor(double rel_tol, int max_iter) {
  sv::StopCriteria c;
  c.rel_tol = rel_tol;
  c.abs_tol = 0.0;
  c.max_iter = max_iter;
  c.stagnation_window = max_iter + 1;
  sv::ConvergenceMonitor m;
  m.set_criteria(c);
  return m;
}

TEST(Fgmres, FiniteTerminationWithoutRestart) {
  // A dense, non-symmetric, well-conditioned 12 x 12 matrix: diagonal 4 plus random entries.
  constexpr int n = 12;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<std::vector<std::pair<la::Index, double>>> rows(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) rows[i].push_back({j, (i == j ? 4.0 : 0.0) + u(rng)});
  const auto a = tumble::test::assemble(n, n, rows);
  const Vector b = random_vector(n, 4);
  Vector x;
  std::vector<Vector> v, z;
  auto mon = monitor(1e-13, 50);
  const sv::SolveReport r = sv::fgmres<Space>(
      [&](const Vector& in, Vector& out) { a->apply(in, out); },
      [](const Vector& in, Vector& out) { Space::copy(in, out); }, b, x, mon, 50, v, z);
  EXPECT_TRUE(r.ok()) << sv::to_string(r.status);
  EXPECT_LE(r.iterations, n);
  // Round-off: the Arnoldi basis loses orthogonality at about 1e-15 per step.
  EXPECT_LT(residual(*a, x, b), 1e-12 * la::norm2(b));
}

TEST(Fgmres, ConvectionDiffusionWithIluMatchesDirectSolve) {
  const auto prob = tumble::test::convection_diffusion_2d(32, 0.01, 1.0, 0.5);
  sv::Ilu0Solver ilu(prob.matrix, prob.filter);
  ilu.init_symbolic();
  ilu.init_numeric();
  Vector b = random_vector(prob.matrix->rows(), 5);
  prob.filter->filter_def(b);
  sv::UmfpackSolver direct(prob.matrix, prob.filter);
  direct.init_symbolic();
  direct.init_numeric();
  Vector exact;
  direct.apply(exact, b);

  for (int restart : {60, 5}) {
    Vector x;
    std::vector<Vector> v, z;
    auto mon = monitor(1e-10, 2000);
    const sv::SolveReport r = sv::fgmres<Space>(
        [&](const Vector& in, Vector& out) { prob.matrix->apply(in, out); },
        [&](const Vector& in, Vector& out) { ilu.apply(out, in); }, b, x, mon, restart, v, z);
    ASSERT_EQ(r.status, sv::SolveStatus::converged) << "restart " << restart;
    const double true_res = residual(*prob.matrix, x, b);
    // The true residual is the reported one up to round-off in the recurrences (1e-10 of b is
    // far above it) ...
    EXPECT_LT(true_res, 2e-10 * la::norm2(b)) << "restart " << restart;
    // ... and the error is bounded by the condition number times it: 1e-6 is generous for
    // this diagonally dominant upwind matrix.
    double err = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      err = std::max(err, std::abs(x[i] - exact[i]));
      scale = std::max(scale, std::abs(exact[i]));
    }
    EXPECT_LT(err, 1e-6 * scale) << "restart " << restart;
    std::printf("restart %d: %d iterations\n", restart, r.iterations);
  }
}

TEST(Fgmres, VaryingPreconditionerStillSolves) {
  const auto prob = tumble::test::convection_diffusion_2d(24, 0.05, -0.7, 1.0);
  sv::Ilu0Solver ilu(prob.matrix, prob.filter);
  sv::JacobiSolver jac(prob.matrix, prob.filter, 0.8);
  for (sv::Solver* s : {static_cast<sv::Solver*>(&ilu), static_cast<sv::Solver*>(&jac)}) {
    s->init_symbolic();
    s->init_numeric();
  }
  Vector b = random_vector(prob.matrix->rows(), 6);
  prob.filter->filter_def(b);
  int calls = 0;
  Vector x;
  std::vector<Vector> v, z;
  auto mon = monitor(1e-9, 500);
  const sv::SolveReport r =
      sv::fgmres<Space>([&](const Vector& in, Vector& out) { prob.matrix->apply(in, out); },
                        [&](const Vector& in, Vector& out) {
                          if (calls++ % 2 == 0)
                            ilu.apply(out, in);
                          else
                            jac.apply(out, in);
                        },
                        b, x, mon, 40, v, z);
  ASSERT_EQ(r.status, sv::SolveStatus::converged);
  EXPECT_LT(residual(*prob.matrix, x, b), 2e-9 * la::norm2(b));
}

TEST(Fgmres, ZeroRightHandSideNeedsNoIteration) {
  const auto prob = tumble::test::convection_diffusion_2d(8, 0.1, 1.0, 1.0);
  const Vector b(prob.matrix->rows(), 0.0);
  Vector x(3, 7.0);  // overwritten: the solve starts from zero
  std::vector<Vector> v, z;
  auto mon = monitor(1e-8, 10);
  const sv::SolveReport r = sv::fgmres<Space>(
      [&](const Vector& in, Vector& out) { prob.matrix->apply(in, out); },
      [](const Vector& in, Vector& out) { Space::copy(in, out); }, b, x, mon, 5, v, z);
  EXPECT_EQ(r.status, sv::SolveStatus::converged);
  EXPECT_EQ(r.iterations, 0);
  ASSERT_EQ(x.size(), b.size());
  EXPECT_EQ(la::norm2(x), 0.0);
}

}  // namespace
