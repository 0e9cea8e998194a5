/// Stepper: what the one run loop (simulation.hpp) advances. A DEM-only, a fluid-only and a
/// coupled variant (dem_stepper.hpp, fluid_stepper.hpp, coupled_stepper.hpp) each own their
/// state (mesh hierarchy, solvers, particles) and know how to take one step, save it into a
/// checkpoint and restore it; the loop owns the clock, the outputs, the signals, the progress
/// line, the divergence and non-convergence handling, the checkpoints and the summary, written
/// once for all three. The state is exposed to the outputs as one RunState view (a snapshot
/// the writers read). docs/run-loop.md "The stepper interface".
/// For distributed runs (a later issue) a stepper's state becomes owned + ghost entities and
/// its figures reductions; the loop does not change.
#pragma once

#include <cstddef>
#include <string>

#include "app/fluid_output_files.hpp"
#include "core/timer.hpp"
#include "io/checkpoint_file.hpp"

namespace tumble::dem {
class DemSystem;
}
namespace tumble::fluid {
class NavierStokes;
class PressureProbes;
}  // namespace tumble::fluid
namespace tumble::coupling {
class CoupledSystem;
}

namespace tumble::config {
struct CaseParams;
}

namespace tumble::app {

struct FluidCase;
struct FluidModel;

/// What the outputs read: the parts of the state a run has (null where it has none).
struct RunState {
  const dem::DemSystem* dem = nullptr;
  const fluid::NavierStokes* fluid = nullptr;
  const coupling::CoupledSystem* coupling = nullptr;
  const FluidCase* fluid_case = nullptr;          ///< with `fluid`
  const fluid::PressureProbes* probes = nullptr;  ///< with `fluid`, when the case has probes
};

/// What one step reports to the loop.
struct StepOutcome {
  StepFigures figures;             ///< the fluid step's figures (zero for a DEM step)
  std::string diverged;            ///< why the step diverged; empty: it did not
  std::string diverged_subject;    ///< what diverged ("the fluid solver", "the DEM")
  std::string hint;                ///< what the user may change when it diverged
  std::string not_converged;       ///< what did not converge; empty: every solve did
  std::size_t points_outside = 0;  ///< AP1 force points outside the mesh
  std::string left_domain;         ///< a particle that left the domain or the mesh; empty: none
  std::string steady;              ///< why the run is steady (ends it); empty: not steady
};

class Stepper {
 public:
  virtual ~Stepper() = default;

  /// "dem", "fluid" or "coupled" (the checkpoint's kind).
  virtual const char* kind() const = 0;
  /// The clock's nominal step and whether every step has it (false: CFL-limited).
  virtual double dt() const = 0;
  virtual bool uniform() const { return true; }
  /// Whether the last step may be shortened to end at t_end (fluid-only runs); otherwise the
  /// run ends with the first step whose time is within dt / 2 of t_end.
  virtual bool shortens_last_step() const { return false; }
  /// The size of the next step (<= dt; smaller under a CFL limit).
  virtual double next_step_size() const { return dt(); }
  /// One step of size h ending at the clock's time t_end (every part stamped with t_end).
  virtual StepOutcome advance(double h, double t_end) = 0;

  /// The RunState of the stepper's parts (written once for all steppers).
  RunState state() const;
  /// The state into `c`: the /dem, /fluid with /time_stepping and /coupling parts of the parts
  /// the stepper has (state()); the loop fills the rest. Written once for all steppers.
  void save(io::Checkpoint& c) const;
  /// The state from a checkpoint read from `file` (kind checked by the loop) into the parts
  /// the stepper has, each checked against the case first. Throws core::InputError(file, ...)
  /// naming the mismatch with the case or the invalid content.
  void restore(const io::Checkpoint& c, const std::string& file);

  /// Log lines at start-up (case, sizes, steps, threads); `out_dir` for the user.
  virtual void announce(const std::string& out_dir) const = 0;
  /// The stepper's part of the progress line (after time, step, rate and ETA).
  virtual std::string progress(const StepOutcome& last) const = 0;
  /// The stepper's part of the run summary, for `steps` steps in `wall` seconds.
  virtual std::string summary(long steps, double wall) const = 0;
  /// Adds the stepper's own phase timings (fluid assembly, DEM, ...) to `timers`.
  virtual void add_timings(core::PhaseTimers& timers) const = 0;

 protected:
  explicit Stepper(const config::CaseParams& params) : params_(params) {}

  /// The parts of the state a stepper advances (null where it has none): the DEM system, the
  /// fluid (mesh hierarchy, fluid case, probes and the Navier-Stokes solver, which restore()
  /// changes through its pointer) and the coupled system.
  struct Parts {
    dem::DemSystem* dem = nullptr;
    const FluidModel* fluid = nullptr;
    coupling::CoupledSystem* coupling = nullptr;
  };
  virtual Parts parts() const = 0;

  const config::CaseParams& params_;
};

}  // namespace tumble::app
