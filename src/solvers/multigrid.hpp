/// Geometric multigrid on a level hierarchy (Hackbusch, Multi-Grid Methods and Applications,
/// 1985; Trottenberg, Oosterlee & Schueller, Multigrid, 2001, 2.4): per level a matrix, a
/// filter (the same kind of constraints on every level), pre- and post-smoothers (any Solver)
/// and the prolongation P_l from level l-1 (fine x coarse CSR, assembled by fem); the
/// restriction is its explicit transpose R_l = P_l^T, formed in init_symbolic(). Level 0 is
/// the coarsest and is solved by the coarse solver (any Solver; default UMFPACK).
///
/// One cycle on level l for the defect d (correction c, starting from 0):
///   pre-smoothing: pre_steps times  c += S_pre(d - A c)   (the first from c = 0: c = S(d)),
///   coarse-grid correction: d_c = R (d - A c), filtered; then on level l-1
///     V: one V-cycle; W: two W-cycles; F: one F-cycle then one V-cycle
///     (the second visit solves for the defect left by the first); on level 0 the coarse
///     solver replaces the cycle;  c += P c_c (correction-filtered),
///   post-smoothing: post_steps times  c += S_post(d - A c).
/// Every defect gets the level's defect filter, every correction its correction filter. Each
/// smoother application is one apply() (its own steps: the smoother's fixed-steps count).
/// As a solver (default; StopCriteria{}): iterations = cycles, the fine defect d - A c is
/// measured after every cycle. The first cycle starts from c = 0; each further one continues
/// from the current c, its first smoothing step using that measured defect (so the finest
/// level needs no separate correction vector). As a preconditioner: set_fixed_steps(cycles),
/// status fixed_steps.
/// apply_multi (m components interleaved, linalg/components.hpp) runs the same cycles on all
/// components at once: every product, transfer and smoother application reads its matrix
/// once for the m components (CsrMatrix::apply_multi, Ilu0Solver::apply_multi). In criteria
/// mode each component has its own monitor; a component that has met its criteria gets no
/// further corrections (its fine defects are zeroed for the remaining cycles), so each component's
/// correction and report are those of apply() on it alone (to round-off: the interleaved
/// kernels fuse multiply-adds as the compiler chooses). The work vectors hold m
/// components (sized at the first apply with m).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/enum_names.hpp"
#include "linalg/components.hpp"
#include "solvers/iterative_solver.hpp"

namespace tumble::solvers {

enum class CycleType { V, F, W };
/// The case-file spellings of `cycle` (core/enum_names.hpp).
constexpr auto enum_names(CycleType) { return core::in_order<CycleType>({"V", "F", "W"}); }
inline const char* to_string(CycleType c) { return core::to_string(c).data(); }

/// One level of the hierarchy (deal.II's MGLevelObject entries in one struct).
struct MultigridLevel {
  std::shared_ptr<const linalg::CsrMatrix> matrix;
  std::shared_ptr<const linalg::Filter> filter;           ///< may be null
  std::shared_ptr<Solver> pre_smoother;                   ///< unused (may be null) on level 0
  std::shared_ptr<Solver> post_smoother;                  ///< may be the same object as pre
  std::shared_ptr<const linalg::CsrMatrix> prolongation;  ///< level l-1 -> l; null on level 0
};

class MultigridSolver final : public IterativeSolver {
 public:
  /// levels[0] coarsest ... levels.back() finest (the system apply() solves). coarse: null
  /// gives an UmfpackSolver on level 0 (with its filter). Throws core::Error on inconsistent
  /// sizes or missing smoothers/prolongations.
  MultigridSolver(std::vector<MultigridLevel> levels, std::shared_ptr<Solver> coarse = nullptr,
                  CycleType cycle = CycleType::V, int pre_steps = 2, int post_steps = 2);
  /// Restrictions R_l = P_l^T, work vectors, then the smoothers' and coarse solver's set-up.
  void init_symbolic() override;
  /// The smoothers' and the coarse solver's init_numeric().
  void init_numeric() override;
  SolveReport apply(Vector& cor, const Vector& def) override;
  void apply_multi(int m, Vector& cor, Vector& def, SolveReport* reports) override;
  std::string describe(int indent = 0) const override;

  int num_levels() const { return static_cast<int>(levels_.size()); }
  CycleType cycle() const { return cycle_; }
  int pre_steps() const { return pre_steps_; }
  int post_steps() const { return post_steps_; }

 private:
  struct Work {
    linalg::CsrMatrix restriction;  ///< P^T (level >= 1)
    Vector c, d;                    ///< input defect / output correction of a visit from above
    Vector c2, d2;                  ///< the second visit of W and F cycles
    Vector r, t;                    ///< defect and smoother/prolongation output on this level
  };
  /// Cycles for m_ = m components (the body of apply and apply_multi) on the defect d_top,
  /// which is filtered in place (apply: a copy of its def in d_top_; apply_multi: its def).
  void solve(int m, Vector& cor, Vector& d_top, SolveReport* reports);
  /// Work vectors for m components.
  void size_work(int m);
  /// How a cycle or smoothing starts: from c = 0; from the current c; from the current c
  /// whose defect d - A c the level's work vector r already holds.
  enum class Start { zero, current, defect_known };
  /// One cycle of kind on level l for A c = d, from `start`.
  void cycle(int l, Vector& c, const Vector& d, CycleType kind, Start start);
  /// r = d - A_l c, defect-filtered (on the finest level the frozen components zeroed).
  void defect(int l, const Vector& c, const Vector& d, Vector& r);
  /// c += S(d - A c) `steps` times, from `start` (zero: the first step is c = S(d)).
  void smooth(int l, Solver& s, int steps, Vector& c, const Vector& d, Start start);

  std::vector<MultigridLevel> levels_;
  std::shared_ptr<Solver> coarse_;
  CycleType cycle_;
  int pre_steps_, post_steps_;
  std::vector<Work> work_;
  Vector d_top_;              ///< apply(): the filtered copy of def (apply_multi works in its def)
  Vector r_top_, delta_top_;  ///< current defect, cycle output
  int m_ = 1;                 ///< components of the current apply
  std::vector<ConvergenceMonitor> component_monitors_;  ///< apply_multi, criteria mode
  std::array<bool, linalg::kMaxComponents> frozen_{};   ///< components done (apply_multi)
  std::vector<SolveReport> smoother_reports_;           ///< m_ reports of a smoother call
  bool ready_ = false;
};

}  // namespace tumble::solvers
