/// ConvergenceMonitor and the describe helpers (iterative_solver.hpp).
#include "solvers/iterative_solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace tumble::solvers {

void ConvergenceMonitor::set_criteria(const StopCriteria& c) {
  if (c.max_iter < 0 || c.min_iter < 0 || !(c.rel_tol >= 0.0) || !(c.abs_tol >= 0.0))
    throw core::Error("StopCriteria: negative tolerance or iteration count");
  fixed_ = false;
  criteria_ = c;
  hist_.reserve(static_cast<std::size_t>(c.max_iter) + 1);
}

void ConvergenceMonitor::set_fixed(int steps, bool monitor) {
  if (steps < 0) throw core::Error("fixed-steps mode: negative number of steps");
  fixed_ = true;
  steps_ = steps;
  monitor_ = monitor;
  hist_.reserve(static_cast<std::size_t>(steps) + 1);
}

bool ConvergenceMonitor::start(double r0) {
  hist_.clear();
  k_ = 0;
  if (monitored()) hist_.push_back(r0);
  if (fixed_) {
    status_ = SolveStatus::fixed_steps;
    if (monitor_ && !std::isfinite(r0)) {
      status_ = SolveStatus::diverged;
      return true;
    }
    return steps_ == 0;
  }
  if (!std::isfinite(r0)) {
    status_ = SolveStatus::diverged;
    return true;
  }
  // A zero (or already small enough) defect needs no iteration.
  if (criteria_.min_iter == 0 && (r0 == 0.0 || r0 <= criteria_.abs_tol)) {
    status_ = SolveStatus::converged;
    return true;
  }
  status_ = SolveStatus::max_iterations;
  return criteria_.max_iter == 0;
}

bool ConvergenceMonitor::step(double r) {
  ++k_;
  if (monitored()) hist_.push_back(r);
  return decide();
}

void ConvergenceMonitor::force(SolveStatus status, double r) {
  ++k_;
  if (monitored()) hist_.push_back(r);
  status_ = status;
}

bool ConvergenceMonitor::decide() {
  if (fixed_) {
    if (monitor_ && !std::isfinite(hist_.back())) {
      status_ = SolveStatus::diverged;
      return true;
    }
    return k_ >= steps_;
  }
  const StopCriteria& c = criteria_;
  const double r0 = hist_.front(), r = hist_.back();
  if (!std::isfinite(r)) {
    status_ = SolveStatus::diverged;
    return true;
  }
  if (k_ >= c.min_iter && (r <= c.rel_tol * r0 || r <= c.abs_tol)) {
    status_ = SolveStatus::converged;
    return true;
  }
  if (r > c.divergence_factor * r0) {
    status_ = SolveStatus::diverged;
    return true;
  }
  const int w = c.stagnation_window;
  if (w > 0 && k_ >= w) {
    // Flat over the window: all of ||d_{k-w}||..||d_k|| within the factor stagnation_ratio
    // of each other (so also less than 1 % improvement over the window).
    double lo = r, hi = r;
    for (int j = k_ - w; j < k_; ++j) {
      lo = std::min(lo, hist_[static_cast<std::size_t>(j)]);
      hi = std::max(hi, hist_[static_cast<std::size_t>(j)]);
    }
    if (lo > c.stagnation_ratio * hi) {
      status_ = SolveStatus::stagnated;
      return true;
    }
  }
  if (k_ >= c.max_iter) {
    status_ = SolveStatus::max_iterations;
    return true;
  }
  return false;
}

SolveReport ConvergenceMonitor::report() const {
  SolveReport rep;
  rep.status = status_;
  rep.iterations = k_;
  if (!hist_.empty()) {
    rep.initial_residual = hist_.front();
    rep.final_residual = hist_.back();
  }
  return rep;
}

std::vector<double> ConvergenceMonitor::history() const { return hist_; }

std::string IterativeSolver::describe_iteration() const {
  if (monitor_.fixed()) return fmt::format("steps={}", monitor_.steps());
  const StopCriteria& c = monitor_.criteria();
  std::string s = fmt::format("rel_tol={}", format_number(c.rel_tol));
  if (c.abs_tol > 0.0) s += fmt::format(" abs_tol={}", format_number(c.abs_tol));
  s += fmt::format(" max_iter={}", c.max_iter);
  if (c.min_iter > 0) s += fmt::format(" min_iter={}", c.min_iter);
  return s;
}

namespace {

/// "1e-08" -> "1e-8", "2.5e+06" -> "2.5e6".
std::string compact_exponent(const std::string& s) {
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  std::string mant = s.substr(0, e), ex = s.substr(e + 1);
  bool neg = false;
  if (!ex.empty() && (ex[0] == '+' || ex[0] == '-')) {
    neg = ex[0] == '-';
    ex.erase(0, 1);
  }
  ex.erase(0, std::min(ex.find_first_not_of('0'), ex.size() - 1));
  return mant + "e" + (neg ? "-" : "") + ex;
}

}  // namespace

std::string format_number(double v) {
  if (!std::isfinite(v)) return fmt::format("{}", v);
  std::string plain = compact_exponent(fmt::format("{}", v));
  if (plain.find_first_of(".e") == std::string::npos) plain += ".0";
  // The shortest exponent form that reads back as v, if it is shorter (1e-4, not 0.0001).
  for (int p = 0; p <= 17; ++p) {
    const std::string s = fmt::format("{:.{}e}", v, p);
    if (std::stod(s) == v) {
      const std::string e = compact_exponent(s);
      return e.size() < plain.size() ? e : plain;
    }
  }
  return plain;
}

std::string with_role(const std::string& child, int indent, const std::string& role) {
  std::string out = child;
  out.insert(std::min(out.size(), static_cast<std::size_t>(std::max(indent, 0))), role + " ");
  return out;
}

FixedStepsScope::FixedStepsScope(Solver& s, int steps) {
  if (steps <= 0) return;
  solver_ = dynamic_cast<IterativeSolver*>(&s);
  if (!solver_) return;
  was_fixed_ = solver_->fixed_steps();
  was_monitored_ = solver_->monitored_fixed();
  old_steps_ = solver_->steps();
  old_criteria_ = solver_->stop_criteria();
  solver_->set_fixed_steps(steps);
}

FixedStepsScope::~FixedStepsScope() {
  if (!solver_) return;
  if (was_fixed_)
    solver_->set_fixed_steps(old_steps_, was_monitored_);
  else
    solver_->set_stop_criteria(old_criteria_);
}

}  // namespace tumble::solvers
