/// Geometric multigrid cycles (multigrid.hpp).
#include "solvers/multigrid.hpp"

#include <fmt/format.h>

#include <set>

#include "core/error.hpp"
#include "linalg/vector_ops.hpp"
#include "solvers/umfpack_solver.hpp"

namespace tumble::solvers {

MultigridSolver::MultigridSolver(std::vector<MultigridLevel> levels, std::shared_ptr<Solver> coarse,
                                 CycleType cycle, int pre_steps, int post_steps)
    : levels_(std::move(levels)),
      coarse_(std::move(coarse)),
      cycle_(cycle),
      pre_steps_(pre_steps),
      post_steps_(post_steps) {
  if (levels_.empty()) throw core::Error("MultigridSolver: no levels");
  if (pre_steps_ < 0 || post_steps_ < 0)
    throw core::Error("MultigridSolver: negative number of smoothing steps");
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    MultigridLevel& lv = levels_[l];
    if (!lv.matrix || lv.matrix->rows() != lv.matrix->cols())
      throw core::Error(fmt::format("MultigridSolver: level {} needs a square matrix", l));
    if (l == 0) continue;
    if (!lv.post_smoother) lv.post_smoother = lv.pre_smoother;
    if (!lv.pre_smoother) lv.pre_smoother = lv.post_smoother;
    if ((pre_steps_ > 0 || post_steps_ > 0) && !lv.pre_smoother)
      throw core::Error(fmt::format("MultigridSolver: level {} has no smoother", l));
    const linalg::CsrMatrix* p = lv.prolongation.get();
    if (!p || p->rows() != lv.matrix->rows() || p->cols() != levels_[l - 1].matrix->rows())
      throw core::Error(fmt::format(
          "MultigridSolver: level {} needs a prolongation of size {} x {} (fine x coarse)", l,
          lv.matrix->rows(), levels_[l - 1].matrix->rows()));
  }
  if (!coarse_) coarse_ = std::make_shared<UmfpackSolver>(levels_[0].matrix, levels_[0].filter);
  set_stop_criteria(StopCriteria{});
}

void MultigridSolver::init_symbolic() {
  const std::size_t nl = levels_.size();
  work_.clear();
  work_.resize(nl);
  for (std::size_t l = 0; l < nl; ++l) {
    Work& w = work_[l];
    const auto n = static_cast<std::size_t>(levels_[l].matrix->rows());
    if (l + 1 < nl)
      for (Vector* v : {&w.c, &w.d, &w.c2, &w.d2}) v->assign(n, 0.0);
    if (l >= 1) {
      w.restriction = levels_[l].prolongation->transpose();
      w.r.assign(n, 0.0);
      w.t.assign(n, 0.0);
    }
  }
  const auto nf = static_cast<std::size_t>(levels_.back().matrix->rows());
  r_top_.assign(nf, 0.0);
  delta_top_.assign(nf, 0.0);
  d_top_.assign(nf, 0.0);
  std::set<Solver*> done;
  for (std::size_t l = 1; l < nl; ++l)
    for (Solver* s : {levels_[l].pre_smoother.get(), levels_[l].post_smoother.get()})
      if (s && done.insert(s).second) s->init_symbolic();
  coarse_->init_symbolic();
  ready_ = false;
}

void MultigridSolver::init_numeric() {
  if (work_.size() != levels_.size()) init_symbolic();
  std::set<Solver*> done;
  for (std::size_t l = 1; l < levels_.size(); ++l)
    for (Solver* s : {levels_[l].pre_smoother.get(), levels_[l].post_smoother.get()})
      if (s && done.insert(s).second) s->init_numeric();
  coarse_->init_numeric();
  ready_ = true;
}

void MultigridSolver::defect(int l, const Vector& c, const Vector& d, Vector& r) {
  const MultigridLevel& lv = levels_[static_cast<std::size_t>(l)];
  linalg::copy(d, r);
  lv.matrix->apply(c, r, -1.0, 1.0);
  if (lv.filter) lv.filter->filter_def(r);
}

void MultigridSolver::smooth(int l, Solver& s, int steps, Vector& c, const Vector& d,
                             bool zero_start) {
  Work& w = work_[static_cast<std::size_t>(l)];
  for (int i = 0; i < steps; ++i) {
    if (i == 0 && zero_start) {
      s.apply(c, d);
      continue;
    }
    defect(l, c, d, w.r);
    s.apply(w.t, w.r);
    linalg::axpy(1.0, w.t, c);
  }
}

void MultigridSolver::cycle(int l, Vector& c, const Vector& d, CycleType kind) {
  if (l == 0) {
    coarse_->apply(c, d);
    if (levels_[0].filter) levels_[0].filter->filter_cor(c);
    return;
  }
  const auto lu = static_cast<std::size_t>(l);
  const MultigridLevel& lv = levels_[lu];
  Work& w = work_[lu];
  Work& wc = work_[lu - 1];
  const linalg::Filter* coarse_filter = levels_[lu - 1].filter.get();

  if (pre_steps_ > 0)
    smooth(l, *lv.pre_smoother, pre_steps_, c, d, true);
  else
    linalg::fill(c, 0.0);

  defect(l, c, d, w.r);
  w.restriction.apply(w.r, wc.d);
  if (coarse_filter) coarse_filter->filter_def(wc.d);
  cycle(l - 1, wc.c, wc.d, kind);
  if (kind != CycleType::V) {
    // Second visit of the coarser level, on the defect the first one left.
    defect(l - 1, wc.c, wc.d, wc.d2);
    cycle(l - 1, wc.c2, wc.d2, kind == CycleType::W ? CycleType::W : CycleType::V);
    linalg::axpy(1.0, wc.c2, wc.c);
  }
  lv.prolongation->apply(wc.c, w.t);
  if (lv.filter) lv.filter->filter_cor(w.t);
  linalg::axpy(1.0, w.t, c);

  if (post_steps_ > 0) smooth(l, *lv.post_smoother, post_steps_, c, d, false);
}

SolveReport MultigridSolver::apply(Vector& cor, const Vector& def) {
  if (!ready_) throw core::Error("MultigridSolver::apply before init_numeric()");
  const int top = static_cast<int>(levels_.size()) - 1;
  const MultigridLevel& fine = levels_.back();
  if (def.size() != d_top_.size()) throw core::Error("MultigridSolver::apply: wrong size");
  cor.resize(d_top_.size());
  linalg::copy(def, d_top_);
  if (fine.filter) fine.filter->filter_def(d_top_);
  const bool measure = monitor_.needs_residuals();
  if (monitor_.start(measure ? linalg::norm2(d_top_) : 0.0)) {
    linalg::fill(cor, 0.0);
    return monitor_.report();
  }
  cycle(top, cor, d_top_, cycle_);
  for (;;) {
    const bool another = !monitor_.fixed() || monitor_.iterations() + 1 < monitor_.steps();
    if (measure || another) defect(top, cor, d_top_, r_top_);
    if (monitor_.step(measure ? linalg::norm2(r_top_) : 0.0)) break;
    cycle(top, delta_top_, r_top_, cycle_);
    linalg::axpy(1.0, delta_top_, cor);
  }
  if (fine.filter) fine.filter->filter_cor(cor);
  return monitor_.report();
}

std::string MultigridSolver::describe(int indent) const {
  std::string s =
      fmt::format("{:{}}multigrid {}({},{}) levels={} {}\n", "", indent, to_string(cycle_),
                  pre_steps_, post_steps_, levels_.size(), describe_iteration());
  if (levels_.size() > 1) {
    const MultigridLevel& f = levels_.back();
    const std::string pre = f.pre_smoother->describe(indent + 2);
    const std::string post = f.post_smoother->describe(indent + 2);
    if (pre == post) {
      s += with_role(pre, indent + 2, "smoother");
    } else {
      s += with_role(pre, indent + 2, "pre-smoother");
      s += with_role(post, indent + 2, "post-smoother");
    }
  }
  s += with_role(coarse_->describe(indent + 2), indent + 2, "coarse");
  return s;
}

}  // namespace tumble::solvers
