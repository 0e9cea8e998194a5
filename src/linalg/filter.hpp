/// Filters: how every constraint enters a linear system (FEAT3's idea, DESIGN.md section 6).
/// A filter is applied the same way on every multigrid level:
///   filter_rhs / filter_sol: impose the constrained values (Dirichlet data; rigid-body
///     velocities of the fictitious boundary method later),
///   filter_def / filter_cor: zero the constrained components of defects and corrections,
///   filter_mat: replace constrained rows by unit rows.
/// UnitFilter: Dirichlet DoFs with values. MeanFilter: removes the (weighted) mean, for the
/// pressure of a closed domain. FilterChain: several filters in order.
#pragma once

#include <memory>
#include <vector>

#include "linalg/csr_matrix.hpp"

namespace tumble::linalg {

class Filter {
 public:
  virtual ~Filter() = default;
  virtual void filter_rhs(Vector& b) const = 0;
  virtual void filter_sol(Vector& x) const = 0;
  virtual void filter_def(Vector& d) const = 0;
  virtual void filter_cor(Vector& c) const = 0;
  virtual void filter_mat(CsrMatrix& a) const = 0;
  /// filter_def / filter_cor on each of m components stored interleaved (v[m i + c],
  /// linalg/components.hpp). The default copies each component out and back; m = 1 is
  /// filter_def / filter_cor.
  virtual void filter_def_multi(int m, Vector& d) const;
  virtual void filter_cor_multi(int m, Vector& c) const;
};

/// x[dofs[k]] = values[k] (rhs/sol), 0 (def/cor); unit rows in the matrix.
class UnitFilter final : public Filter {
 public:
  UnitFilter() = default;
  UnitFilter(std::vector<Index> dofs, std::vector<double> values);
  /// Replaces DoFs and values in place (objects holding this filter see the new ones; e.g.
  /// the fictitious boundary's constraints changing between time steps).
  void assign(std::vector<Index> dofs, std::vector<double> values);
  const std::vector<Index>& dofs() const { return dofs_; }
  std::vector<double>& values() { return values_; }
  const std::vector<double>& values() const { return values_; }
  void filter_rhs(Vector& b) const override;
  void filter_sol(Vector& x) const override;  ///< = filter_rhs
  void filter_def(Vector& d) const override;
  void filter_cor(Vector& c) const override;
  void filter_mat(CsrMatrix& a) const override;
  void filter_def_multi(int m, Vector& d) const override;
  void filter_cor_multi(int m, Vector& c) const override { filter_def_multi(m, c); }

 private:
  std::vector<Index> dofs_;
  std::vector<double> values_;
};

/// For a symmetric operator whose kernel is the constant vector (Q0 pressure of a closed
/// domain): sol/cor get weighted mean zero, x -= (w.x / w.1) 1 (w = element volumes: zero
/// pressure mean); rhs/def are projected onto the range, d -= (1.d / n) 1.
/// filter_mat does nothing (the singular system is solved in the complement).
/// With `fixed` DoFs (unit rows of the operator whose value is 0, e.g. pressure DoFs of
/// elements all of whose faces are Dirichlet, whose rows are decoupled): the kernel is the
/// constant on the other ("free") DoFs, so the mean and the projection run over the free DoFs
/// only and the fixed ones are set to 0 in all four vector filters; filter_mat puts unit rows
/// there. Without fixed DoFs the behaviour is the plain one above.
class MeanFilter final : public Filter {
 public:
  explicit MeanFilter(std::vector<double> weights, std::vector<Index> fixed = {});
  /// Fixed DoFs, ascending and unique.
  const std::vector<Index>& fixed_dofs() const { return fixed_; }
  /// Number of DoFs not fixed (0: every DoF fixed, the filter only zeroes).
  std::size_t free_count() const { return weights_.size() - fixed_.size(); }
  void filter_rhs(Vector& b) const override;  ///< = filter_def: onto the range
  void filter_sol(Vector& x) const override;  ///< = filter_cor: weighted mean zero
  void filter_def(Vector& d) const override;
  void filter_cor(Vector& c) const override;
  void filter_mat(CsrMatrix& a) const override;  ///< unit rows at the fixed DoFs only

 private:
  std::vector<double> weights_;  ///< zero at fixed DoFs
  double weight_sum_ = 0.0;
  std::vector<Index> fixed_;
  Vector free_;  ///< 1 at free DoFs, 0 at fixed ones (empty without fixed DoFs)
  double free_count_ = 0.0;
};

class FilterChain final : public Filter {
 public:
  void add(std::shared_ptr<const Filter> f) { filters_.push_back(std::move(f)); }
  void filter_rhs(Vector& b) const override {
    for (auto& f : filters_) f->filter_rhs(b);
  }
  void filter_sol(Vector& x) const override {
    for (auto& f : filters_) f->filter_sol(x);
  }
  void filter_def(Vector& d) const override {
    for (auto& f : filters_) f->filter_def(d);
  }
  void filter_cor(Vector& c) const override {
    for (auto& f : filters_) f->filter_cor(c);
  }
  void filter_mat(CsrMatrix& a) const override {
    for (auto& f : filters_) f->filter_mat(a);
  }
  void filter_def_multi(int m, Vector& d) const override {
    for (auto& f : filters_) f->filter_def_multi(m, d);
  }
  void filter_cor_multi(int m, Vector& c) const override {
    for (auto& f : filters_) f->filter_cor_multi(m, c);
  }

 private:
  std::vector<std::shared_ptr<const Filter>> filters_;
};

}  // namespace tumble::linalg
