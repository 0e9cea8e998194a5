/// Solving several components with one matrix in one pass (linalg/components.hpp,
/// CsrMatrix::apply_multi, Filter::filter_*_multi, Solver::apply_multi): the interleaved
/// kernels must give every component what the one-component kernels give the separate
/// vector, to round-off (the compiler fuses multiply-adds differently in the two loops, so
/// not bitwise; the norms and filters are exact), because the momentum solves of the fluid
/// rely on it to keep results unchanged. Checked for the SpMV, the norms (several summation
/// blocks, 1 and 2 threads),
/// the Dirichlet and mean filters, ILU(0) (one and several blocks, one and two steps) and the
/// multigrid solver in criteria mode (components that need different numbers of cycles, one
/// that is converged at the start), in fixed-steps mode, with W and F cycles and with a
/// smoother that has no multi-component kernel (Jacobi, through the default).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "core/error.hpp"
#include "linalg/components.hpp"
#include "linalg/vector_ops.hpp"
#include "solvers/ilu0.hpp"
#include "solvers/jacobi.hpp"
#include "solvers/multigrid.hpp"
#include "unit/solvers/fd_problems.hpp"

namespace {

namespace la = tumble::linalg;
namespace sv = tumble::solvers;
using la::Vector;
using tumble::test::Grid;

Vector random_vector(std::size_t n, unsigned seed, double scale = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  Vector v(n);
  for (auto& x : v) x = u(rng);
  return v;
}

std::array<Vector, 3> parts_of(int m, const Vector& v) {
  std::array<Vector, 3> p;
  la::deinterleave(m, v, {&p[0], &p[1], &p[2]});
  return p;
}

/// Exact equality of two vectors (EXPECT_EQ on doubles is bitwise).
void expect_same(const Vector& a, const Vector& b, const char* what, int c) {
  ASSERT_EQ(a.size(), b.size()) << what << " component " << c;
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_EQ(a[i], b[i]) << what << " component " << c << " entry " << i;
}

/// Equality to round-off: |a_i - b_i| <= 1e-13 max|b|. One fused against one separate
/// multiply-add differs by at most one rounding (2^-53 ~ 1.1e-16 relative) per operation; the
/// products sum 7-27 terms and the solvers are contractions, so differences stay within a
/// few hundred roundings of the vector's scale.
void expect_close(const Vector& a, const Vector& b, const char* what, int c) {
  ASSERT_EQ(a.size(), b.size()) << what << " component " << c;
  double scale = 0.0;
  for (double v : b) scale = std::max(scale, std::abs(v));
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_LE(std::abs(a[i] - b[i]), 1e-13 * scale)
        << what << " component " << c << " entry " << i << ": " << a[i] << " vs " << b[i];
}

TEST(Components, InterleaveRoundTripAndAxpy) {
  const Vector a = random_vector(7, 1), b = random_vector(7, 2), c = random_vector(7, 3);
  Vector v;
  la::interleave(3, {&a, &b, &c}, v);
  ASSERT_EQ(v.size(), 21u);
  EXPECT_EQ(v[3 * 4 + 1], b[4]);
  auto p = parts_of(3, v);
  expect_same(p[0], a, "x", 0);
  expect_same(p[2], c, "z", 2);
  la::axpy_deinterleaved(3, 2.0, v, {&p[0], &p[1], &p[2]});
  EXPECT_EQ(p[1][5], 3.0 * b[5]);
  Vector bad(6);
  EXPECT_THROW(la::interleave(3, {&a, &bad, &c}, v), tumble::core::Error);
  EXPECT_THROW(la::interleave(4, {&a, &b, &c}, v), tumble::core::Error);
}

TEST(Components, NormsEqualNorm2OfEachComponent) {
  // 3 x 20,001 entries: several of norm2's 4096-entry blocks and a ragged last block, and
  // long enough for the threaded reduction.
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    for (int m : {1, 2, 3}) {
      const Vector v = random_vector(static_cast<std::size_t>(m) * 20001, 7);
      double n[3];
      la::component_norms(m, v, n);
      const auto p = parts_of(m, v);
      for (int c = 0; c < m; ++c) EXPECT_EQ(n[c], la::norm2(p[c])) << m << " " << c;
    }
  }
  omp_set_num_threads(1);
}

TEST(Components, SpmvEqualsApplyPerComponent) {
  const auto prob = tumble::test::poisson_dirichlet(Grid{3, 16});  // 4913 rows: threaded
  const la::CsrMatrix& a = *prob.matrix;
  const auto n = static_cast<std::size_t>(a.rows());
  for (int m : {2, 3}) {
    const Vector x = random_vector(m * n, 11), y0 = random_vector(m * n, 12);
    for (double beta : {0.0, 0.5}) {
      Vector y = y0;
      a.apply_multi(m, x, y, -1.5, beta);
      const auto px = parts_of(m, x), py0 = parts_of(m, y0), py = parts_of(m, y);
      for (int c = 0; c < m; ++c) {
        Vector ref = py0[c];
        a.apply(px[c], ref, -1.5, beta);
        expect_close(py[c], ref, "spmv", c);
      }
    }
  }
  Vector x(2 * n), y(3 * n);
  EXPECT_THROW(a.apply_multi(3, x, y, 1.0, 0.0), tumble::core::Error);
}

TEST(Components, FiltersEqualPerComponent) {
  const Grid g{2, 8};
  const auto prob = tumble::test::poisson_dirichlet(g);
  const auto n = static_cast<std::size_t>(g.size());
  const Vector v = random_vector(3 * n, 5);
  // UnitFilter (own kernel), MeanFilter (the default through copies), and a chain of both.
  auto mean = std::make_shared<la::MeanFilter>(random_vector(n, 6, 1.0));
  la::FilterChain chain;
  chain.add(prob.filter);
  chain.add(mean);
  const la::Filter* filters[] = {prob.filter.get(), mean.get(), &chain};
  for (const la::Filter* f : filters) {
    Vector d = v, c = v;
    f->filter_def_multi(3, d);
    f->filter_cor_multi(3, c);
    const auto pv = parts_of(3, v), pd = parts_of(3, d), pc = parts_of(3, c);
    for (int k = 0; k < 3; ++k) {
      Vector rd = pv[k], rc = pv[k];
      f->filter_def(rd);
      f->filter_cor(rc);
      expect_same(pd[k], rd, "filter_def", k);
      expect_same(pc[k], rc, "filter_cor", k);
    }
  }
}

TEST(Components, Ilu0EqualsApplyPerComponent) {
  const auto prob = tumble::test::poisson_dirichlet(Grid{3, 12});
  const auto n = static_cast<std::size_t>(prob.matrix->rows());
  for (int blocks : {1, 4}) {
    for (int steps : {1, 2}) {
      sv::Ilu0Solver ilu(prob.matrix, prob.filter, blocks);
      ilu.set_fixed_steps(steps);
      ilu.init_symbolic();
      ilu.init_numeric();
      Vector d = random_vector(3 * n, 21);
      prob.filter->filter_def_multi(3, d);
      const auto pd = parts_of(3, d);
      Vector cor;
      sv::SolveReport r[3];
      ilu.apply_multi(3, cor, d, r);
      const auto pc = parts_of(3, cor);
      for (int c = 0; c < 3; ++c) {
        Vector ref;
        const sv::SolveReport rr = ilu.apply(ref, pd[c]);
        expect_close(pc[c], ref, "ilu0", c);
        EXPECT_EQ(r[c].iterations, rr.iterations);
        EXPECT_EQ(r[c].status, rr.status);
      }
    }
  }
}

enum class Smoother { ilu0, jacobi };

/// 3D Poisson hierarchy with 3, 5, 9, 17 points per direction.
std::shared_ptr<sv::MultigridSolver> hierarchy(std::vector<tumble::test::DirichletProblem>& probs,
                                               Smoother sm, sv::CycleType cycle) {
  std::vector<sv::MultigridLevel> levels;
  for (int n = 2; n <= 16; n *= 2) {
    const Grid g{3, n};
    probs.push_back(tumble::test::poisson_dirichlet(g));
    const auto& p = probs.back();
    sv::MultigridLevel lv;
    lv.matrix = p.matrix;
    lv.filter = p.filter;
    if (n > 2) {
      if (sm == Smoother::ilu0)
        lv.pre_smoother = std::make_shared<sv::Ilu0Solver>(p.matrix, p.filter);
      else
        lv.pre_smoother = std::make_shared<sv::JacobiSolver>(p.matrix, p.filter, 6.0 / 7.0);
      lv.prolongation = tumble::test::prolongation(g);
    }
    levels.push_back(lv);
  }
  auto mg = std::make_shared<sv::MultigridSolver>(levels, nullptr, cycle, 2, 1);
  mg->init_symbolic();
  mg->init_numeric();
  return mg;
}

/// apply_multi against apply() on each component: corrections to round-off, the same cycle
/// counts and statuses, the initial residuals bitwise and the final ones to round-off.
void check_multigrid(sv::MultigridSolver& mg, const tumble::test::DirichletProblem& fine,
                     int expect_distinct_counts) {
  const auto n = static_cast<std::size_t>(fine.matrix->rows());
  // Component 0 a random defect, component 1 the same scaled by 1e-6 (it meets abs_tol after
  // fewer cycles), component 2 zero (converged at the start).
  std::array<Vector, 3> parts = {random_vector(n, 31), random_vector(n, 31, 1e-6), Vector(n, 0.0)};
  for (auto& p : parts) fine.filter->filter_def(p);
  Vector d;
  la::interleave(3, {&parts[0], &parts[1], &parts[2]}, d);
  Vector cor;
  sv::SolveReport r[3];
  mg.apply_multi(3, cor, d, r);
  const auto pc = parts_of(3, cor);
  std::vector<int> counts;
  for (int c = 0; c < 3; ++c) {
    Vector ref;
    const sv::SolveReport rr = mg.apply(ref, parts[c]);
    expect_close(pc[c], ref, "multigrid", c);
    EXPECT_EQ(r[c].iterations, rr.iterations) << c;
    EXPECT_EQ(r[c].status, rr.status) << c;
    // The final defect is a difference of terms of the initial defect's size: its round-off
    // is relative to that.
    EXPECT_NEAR(r[c].final_residual, rr.final_residual, 1e-13 * rr.initial_residual) << c;
    EXPECT_EQ(r[c].initial_residual, rr.initial_residual) << c;  // same norm summation
    counts.push_back(rr.iterations);
  }
  std::sort(counts.begin(), counts.end());
  counts.erase(std::unique(counts.begin(), counts.end()), counts.end());
  EXPECT_EQ(static_cast<int>(counts.size()), expect_distinct_counts);
}

TEST(Components, MultigridCriteriaModeEqualsApplyPerComponent) {
  for (auto cycle : {sv::CycleType::V, sv::CycleType::W, sv::CycleType::F}) {
    for (Smoother sm : {Smoother::ilu0, Smoother::jacobi}) {
      std::vector<tumble::test::DirichletProblem> probs;
      auto mg = hierarchy(probs, sm, cycle);
      sv::StopCriteria crit;
      crit.rel_tol = 1e-8;
      crit.abs_tol = 1e-9;  // component 1 (initial defect ~1e-6 x 60) stops early
      mg->set_stop_criteria(crit);
      // Three different counts: 0 (zero defect), the abs_tol stop and the rel_tol stop.
      check_multigrid(*mg, probs.back(), 3);
    }
  }
}

TEST(Components, MultigridFixedStepsEqualsApplyPerComponent) {
  std::vector<tumble::test::DirichletProblem> probs;
  auto mg = hierarchy(probs, Smoother::ilu0, sv::CycleType::V);
  mg->set_fixed_steps(2);
  // Fixed mode: two cycles for each component, including the zero one.
  check_multigrid(*mg, probs.back(), 1);
}

}  // namespace
