/// FluidRunOutput and restore_fluid_run (fluid_run_output.hpp).
#include "app/fluid_run_output.hpp"

#include <fmt/format.h>

#include <array>
#include <optional>
#include <utility>

#include "config/case_schema.hpp"
#include "config/enum_names.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "io/output_files.hpp"

namespace tumble::app {

namespace fs = std::filesystem;

namespace {

const fs::path& created(const fs::path& dir) {
  io::create_output_directory(dir);
  return dir;
}

}  // namespace

io::FluidCheckpoint fluid_checkpoint(const fluid::NavierStokes& ns) {
  fluid::FluidState s = ns.save_state();
  io::FluidCheckpoint c;
  c.time = s.time;
  c.steps = s.steps;
  c.dt = s.last_dt;
  c.mesh = io::mesh_signature(ns.mesh());
  c.velocity = std::move(s.velocity);
  c.pressure = std::move(s.kinematic_pressure);
  c.previous_velocity = std::move(s.previous_velocity);
  return c;
}

fluid::FluidState fluid_state(const io::FluidCheckpoint& c) {
  fluid::FluidState s;
  s.time = c.time;
  s.steps = static_cast<long>(c.steps);
  s.last_dt = c.dt;
  s.velocity = c.velocity;
  s.kinematic_pressure = c.pressure;
  s.previous_velocity = c.previous_velocity;
  return s;
}

io::FluidTimeStepping fluid_time_stepping(const config::CaseParams& params) {
  const config::FluidParams& fp = *params.fluid;
  io::FluidTimeStepping s;
  s.dt = fp.time.dt;
  s.scheme = std::string(config::to_string(fp.time.scheme));
  s.cfl = fp.time.cfl.value_or(0.0);
  return s;
}

io::FluidRunCheckpoint restore_fluid_run(fluid::NavierStokes& ns, const std::string& file,
                                         const config::CaseParams& params) {
  io::FluidRunCheckpoint c = io::read_fluid_run_checkpoint(file);
  auto not_fitting = [&](const std::string& why) {
    return core::InputError(
        file, 0, "",
        fmt::format("checkpoint does not fit the case '{}': {}", params.source_file, why));
  };
  if (const std::string why = io::signature_mismatch(c.fluid.mesh, io::mesh_signature(ns.mesh()));
      !why.empty())
    throw not_fitting("it was written for another mesh: " + why);
  if (const std::string why = io::stepping_mismatch(c.stepping, fluid_time_stepping(params));
      !why.empty())
    throw not_fitting(why);
  try {
    ns.restore_state(fluid_state(c.fluid));
  } catch (const core::Error& e) {
    throw core::InputError(file, 0, "", std::string("invalid checkpoint: ") + e.what());
  }
  if (c.case_name != params.run.name)
    core::log_warning("checkpoint {} was written by case '{}', this case is '{}'", file,
                      c.case_name, params.run.name);
  return c;
}

FluidRunOutput::FluidRunOutput(const config::CaseParams& params, const fs::path& directory,
                               const FluidCase& fc, const fluid::NavierStokes& ns,
                               const fluid::PressureProbes* probes,
                               const io::FluidRunCheckpoint* resume)
    : ns_(ns),
      probes_(probes),
      case_name_(params.run.name),
      stepping_(fluid_time_stepping(params)),
      directory_(created(directory)),
      series_schedule_{params.output.series_interval, true},
      frame_schedule_{params.output.frame_interval, false},
      checkpoint_schedule_{params.run.checkpoint_interval, false},
      checkpoints_(directory_) {
  io::write_text_file_atomic(directory_ / "case.effective.toml",
                             config::effective_config_toml(params));
  io::write_text_file_atomic(directory_ / "solvers.txt", ns.describe());
  std::optional<io::ResumeAt> at;
  if (resume) at = io::ResumeAt{resume->fluid.time};
  series_ = std::make_unique<FluidSeries>(directory_ / "fluid.csv", fc, at);
  if (params.output.frame_interval > 0)
    frames_ = std::make_unique<FluidFrames>(directory_, ns.mesh().finest(), fc.setup, at,
                                            resume ? resume->output.frame_count : 0);
  if (resume) {
    series_schedule_.next = resume->output.next_series;
    frame_schedule_.next = resume->output.next_frame;
    checkpoint_schedule_.next = resume->output.next_checkpoint;
    next_checkpoint_index_ = resume->index + 1;
    frame_count_without_frames_ = resume->output.frame_count;
    last_checkpoint_step_ = ns.step_count();  // the checkpoint of this step exists
  }
}

FluidRunOutput::~FluidRunOutput() = default;

bool FluidRunOutput::row_due(double h) { return series_schedule_.due(ns_.time(), h); }
bool FluidRunOutput::frame_due(double h) { return frame_schedule_.due(ns_.time(), h); }
bool FluidRunOutput::checkpoint_due(double h) { return checkpoint_schedule_.due(ns_.time(), h); }

void FluidRunOutput::write_row(const StepFigures& s) { series_->write(ns_, probes_, s); }

void FluidRunOutput::write_frame() {
  if (frames_) frames_->write(ns_);
}

fs::path FluidRunOutput::write_checkpoint() {
  if (ns_.step_count() == last_checkpoint_step_) return {};
  io::FluidRunCheckpoint c;
  c.case_name = case_name_;
  c.index = next_checkpoint_index_;
  c.stepping = stepping_;
  c.fluid = fluid_checkpoint(ns_);
  c.output.next_frame = frame_schedule_.next;
  c.output.next_series = series_schedule_.next;
  c.output.next_checkpoint = checkpoint_schedule_.next;
  c.output.frame_count =
      frames_ ? static_cast<std::int64_t>(frames_->next_frame()) : frame_count_without_frames_;
  const fs::path path = checkpoints_.write(c);
  last_checkpoint_step_ = ns_.step_count();
  ++next_checkpoint_index_;
  return path;
}

void FluidRunOutput::write_summary(const std::string& text) {
  io::write_text_file_atomic(directory_ / "summary.txt", text);
}

std::size_t FluidRunOutput::rows() const { return series_->rows(); }
std::size_t FluidRunOutput::frames() const { return frames_ ? frames_->frames() : 0; }

}  // namespace tumble::app
