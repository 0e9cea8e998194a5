/// Geometric multigrid cycles (multigrid.hpp).
#include "solvers/multigrid.hpp"

#include <fmt/format.h>

#include <set>

#include "core/error.hpp"
#include "linalg/components.hpp"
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
  for (std::size_t l = 1; l < nl; ++l) work_[l].restriction = levels_[l].prolongation->transpose();
  const int m = m_;
  m_ = 0;  // force the sizing
  size_work(m);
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

void MultigridSolver::size_work(int m) {
  const std::size_t nl = levels_.size();
  const auto mm = static_cast<std::size_t>(m);
  const auto top_rows = static_cast<std::size_t>(levels_.back().matrix->rows());
  if (m == m_ && work_.back().r.size() == mm * top_rows) return;
  for (std::size_t l = 0; l < nl; ++l) {
    Work& w = work_[l];
    const std::size_t n = mm * static_cast<std::size_t>(levels_[l].matrix->rows());
    // Shrinking to fewer components frees the memory of the others.
    for (Vector* v : {&w.c, &w.d, &w.c2, &w.d2, &w.r, &w.t})
      if (v->capacity() > n) Vector().swap(*v);
    if (l + 1 < nl) {
      w.c.assign(n, 0.0);
      w.d.assign(n, 0.0);
    }
    // The second visits of W and F cycles; the coarse solve's work space with m > 1.
    if ((l + 1 < nl && cycle_ != CycleType::V) || (l == 0 && m > 1)) {
      w.c2.assign(n, 0.0);
      w.d2.assign(n, 0.0);
    }
    if (l >= 1 || nl == 1) {  // the finest level's defect and correction, on every level >= 1
      w.r.assign(n, 0.0);
      w.t.assign(n, 0.0);
    }
  }
  if (m > 1 || d_top_.capacity() > top_rows) Vector().swap(d_top_);
  if (m == 1) d_top_.assign(top_rows, 0.0);  // apply_multi filters its def in place instead
  m_ = m;
}

void MultigridSolver::defect(int l, const Vector& c, const Vector& d, Vector& r) {
  const MultigridLevel& lv = levels_[static_cast<std::size_t>(l)];
  linalg::copy(d, r);
  lv.matrix->apply_multi(m_, c, r, -1.0, 1.0);
  if (lv.filter) lv.filter->filter_def_multi(m_, r);
  // Components that have met their criteria take no part in the finest level's cycles.
  if (l + 1 == static_cast<int>(levels_.size()))
    for (int k = 0; k < m_; ++k)
      if (frozen_[static_cast<std::size_t>(k)]) linalg::zero_component(m_, k, r);
}

void MultigridSolver::smooth(int l, Solver& s, int steps, Vector& c, const Vector& d, Start start) {
  Work& w = work_[static_cast<std::size_t>(l)];
  SolveReport* reps = smoother_reports_.data();
  for (int i = 0; i < steps; ++i) {
    if (i == 0 && start == Start::zero) {
      if (m_ == 1) {
        s.apply(c, d);
      } else {
        // apply_multi may use its defect as work space: give it a copy (w.r is free here).
        linalg::copy(d, w.r);
        s.apply_multi(m_, c, w.r, reps);
      }
      continue;
    }
    if (i > 0 || start != Start::defect_known) defect(l, c, d, w.r);
    if (m_ == 1)
      s.apply(w.t, w.r);
    else
      s.apply_multi(m_, w.t, w.r, reps);
    linalg::axpy(1.0, w.t, c);
  }
}

void MultigridSolver::cycle(int l, Vector& c, const Vector& d, CycleType kind, Start start) {
  const auto lu = static_cast<std::size_t>(l);
  Work& w = work_[lu];
  if (l == 0) {
    // From zero: c = C d. A continued cycle (a one-level hierarchy): c += C (d - A c).
    Vector& out = start == Start::zero ? c : w.t;
    const Vector& in = start == Start::zero ? d : w.r;
    if (start == Start::current) defect(0, c, d, w.r);
    if (m_ == 1) {
      coarse_->apply(out, in);
    } else {
      // apply_multi's work space: d itself is needed again by F and W cycles.
      if (&in != &w.d2) linalg::copy(in, w.d2);
      coarse_->apply_multi(m_, out, w.d2, smoother_reports_.data());
    }
    if (levels_[0].filter) levels_[0].filter->filter_cor_multi(m_, out);
    if (start != Start::zero) linalg::axpy(1.0, w.t, c);
    return;
  }
  const MultigridLevel& lv = levels_[lu];
  Work& wc = work_[lu - 1];
  const linalg::Filter* coarse_filter = levels_[lu - 1].filter.get();

  if (pre_steps_ > 0)
    smooth(l, *lv.pre_smoother, pre_steps_, c, d, start);
  else if (start == Start::zero)
    linalg::fill(c, 0.0);

  if (pre_steps_ > 0 || start != Start::defect_known) defect(l, c, d, w.r);
  w.restriction.apply_multi(m_, w.r, wc.d, 1.0, 0.0);
  if (coarse_filter) coarse_filter->filter_def_multi(m_, wc.d);
  cycle(l - 1, wc.c, wc.d, kind, Start::zero);
  if (kind != CycleType::V) {
    // Second visit of the coarser level, on the defect the first one left.
    defect(l - 1, wc.c, wc.d, wc.d2);
    cycle(l - 1, wc.c2, wc.d2, kind == CycleType::W ? CycleType::W : CycleType::V, Start::zero);
    linalg::axpy(1.0, wc.c2, wc.c);
  }
  lv.prolongation->apply_multi(m_, wc.c, w.t, 1.0, 0.0);
  if (lv.filter) lv.filter->filter_cor_multi(m_, w.t);
  linalg::axpy(1.0, w.t, c);

  if (post_steps_ > 0) smooth(l, *lv.post_smoother, post_steps_, c, d, Start::current);
}

SolveReport MultigridSolver::apply(Vector& cor, const Vector& def) {
  if (!ready_) throw core::Error("MultigridSolver::apply before init_numeric()");
  if (def.size() != static_cast<std::size_t>(levels_.back().matrix->rows()))
    throw core::Error("MultigridSolver::apply: wrong size");
  size_work(1);
  linalg::copy(def, d_top_);  // def stays as it is
  SolveReport r;
  solve(1, cor, d_top_, &r);
  return r;
}

void MultigridSolver::apply_multi(int m, Vector& cor, Vector& def, SolveReport* reports) {
  if (m < 1 || m > linalg::kMaxComponents)
    throw core::Error(fmt::format("MultigridSolver::apply_multi: {} components (1 to {})", m,
                                  linalg::kMaxComponents));
  if (m == 1) {
    reports[0] = apply(cor, def);
    return;
  }
  solve(m, cor, def, reports);
}

void MultigridSolver::solve(int m, Vector& cor, Vector& d_top, SolveReport* reports) {
  if (!ready_) throw core::Error("MultigridSolver::apply before init_numeric()");
  const int top = static_cast<int>(levels_.size()) - 1;
  const MultigridLevel& fine = levels_.back();
  const auto mm = static_cast<std::size_t>(m);
  if (d_top.size() != mm * static_cast<std::size_t>(fine.matrix->rows()))
    throw core::Error("MultigridSolver::apply: wrong size");
  size_work(m);
  smoother_reports_.resize(mm);
  frozen_.fill(false);
  // One monitor per component: the solver's own for a single one, copies of it otherwise.
  ConvergenceMonitor* mon[linalg::kMaxComponents] = {&monitor_, nullptr, nullptr};
  if (m > 1) {
    component_monitors_.assign(mm, monitor_);
    for (std::size_t c = 0; c < mm; ++c) mon[c] = &component_monitors_[c];
  }
  double norms[linalg::kMaxComponents] = {};
  cor.resize(d_top.size());
  if (fine.filter) fine.filter->filter_def_multi(m, d_top);
  const bool measure = monitor_.needs_residuals();
  if (measure) linalg::component_norms(m, d_top, norms);
  int running = 0;
  for (int c = 0; c < m; ++c) {
    if (!mon[c]->start(norms[c])) {
      ++running;
    } else if (m > 1) {
      frozen_[static_cast<std::size_t>(c)] = true;
      linalg::zero_component(m, c, d_top);  // its correction stays 0
    }
  }
  if (running == 0) {
    linalg::fill(cor, 0.0);
    for (int c = 0; c < m; ++c) reports[c] = mon[c]->report();
    return;
  }
  cycle(top, cor, d_top, cycle_, Start::zero);
  Vector& r = work_.back().r;  // the fine defect, which the next cycle starts from
  for (;;) {
    // Fixed mode: every component runs the same cycles, mon[0] speaks for all.
    const bool another = !mon[0]->fixed() || mon[0]->iterations() + 1 < mon[0]->steps();
    if (measure || another) defect(top, cor, d_top, r);
    if (measure) linalg::component_norms(m, r, norms);
    for (int c = 0; c < m; ++c) {
      auto& frozen = frozen_[static_cast<std::size_t>(c)];
      if (!frozen && mon[c]->step(norms[c])) {
        --running;
        // No further correction: its defect is zero from here on (defect() sees frozen_).
        if (m > 1) {
          frozen = true;
          linalg::zero_component(m, c, r);
        }
      }
    }
    if (running == 0) break;
    cycle(top, cor, d_top, cycle_, Start::defect_known);
  }
  frozen_.fill(false);
  if (fine.filter) fine.filter->filter_cor_multi(m, cor);
  for (int c = 0; c < m; ++c) reports[c] = mon[c]->report();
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
