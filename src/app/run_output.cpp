/// RunOutput implementation.
#include "app/run_output.hpp"

#include <array>
#include <vector>

#include "config/case_schema.hpp"
#include "io/output_files.hpp"
#include "io/wall_mesh.hpp"

namespace tumble::app {

namespace {

const std::filesystem::path& created(const std::filesystem::path& dir) {
  io::create_output_directory(dir);
  return dir;
}

const std::vector<std::string> kSeriesExtra{"potential_energy", "wall_contacts", "list_rebuilds",
                                            "pair_list_size"};

io::ParticleFrameWriter make_frames(const std::filesystem::path& dir, const io::Checkpoint* r) {
  if (!r) return io::ParticleFrameWriter(dir);
  return io::ParticleFrameWriter(dir, "particles", io::ResumeAt{r->dem.time},
                                 static_cast<std::size_t>(r->output.frame_count));
}

io::SeriesWriter make_series(const std::filesystem::path& path, const io::Checkpoint* r) {
  if (!r) return io::SeriesWriter(path, kSeriesExtra);
  return io::SeriesWriter(path, kSeriesExtra, io::ResumeAt{r->dem.time});
}

}  // namespace

RunOutput::RunOutput(const config::CaseParams& params, const std::filesystem::path& directory,
                     const dem::DemSystem& system, const io::Checkpoint* resume)
    : system_(system),
      case_name_(params.run.name),
      directory_(created(directory)),
      frame_schedule_{params.output.frame_interval, false, 0},  // the row and frame at t = 0
      series_schedule_{params.output.series_interval, true, 0},
      checkpoint_schedule_{params.run.checkpoint_interval, false, 1},  // none at t = 0
      frames_(make_frames(directory_, resume)),
      series_(make_series(directory_ / "series.csv", resume)),
      checkpoints_(directory_) {
  io::write_text_file_atomic(directory_ / "case.effective.toml",
                             config::effective_config_toml(params));
  if (params.output.write_walls && !system.walls().empty())
    io::write_walls(directory_, io::triangulate_walls(system.walls(), params.dem), system.walls());
  if (!params.dem.track.ids.empty()) {
    const auto path = directory_ / "tracked.csv";
    tracked_ =
        resume ? std::make_unique<io::TrackedParticlesWriter>(
                     path, params.dem.track.ids, system.particles(), io::ResumeAt{resume->dem.time})
               : std::make_unique<io::TrackedParticlesWriter>(path, params.dem.track.ids,
                                                              system.particles());
  }
  if (resume) {
    frame_schedule_.next = resume->output.next_frame;
    series_schedule_.next = resume->output.next_series;
    checkpoint_schedule_.next = resume->output.next_checkpoint;
    next_checkpoint_index_ = resume->index + 1;
    // Everything due at the checkpoint's step was written before the checkpoint itself.
    last_series_step_ = last_frame_step_ = last_checkpoint_step_ = resume->dem.steps;
  }
}

void RunOutput::write_due(bool force) {
  const double t = system_.time(), dt = system_.dt();
  if (series_schedule_.due(t, dt) || force) write_series_row();
  if (frame_schedule_.due(t, dt) || force) write_frame();
}

bool RunOutput::checkpoint_due() { return checkpoint_schedule_.due(system_.time(), system_.dt()); }

void RunOutput::write_series_row() {
  if (system_.step_count() == last_series_step_) return;
  last_series_step_ = system_.step_count();
  const auto& ps = system_.particles();
  const auto& st = system_.statistics();
  io::SeriesRow row;
  row.time = system_.time();
  row.kinetic_energy_translational = ps.kinetic_energy_translational();
  row.kinetic_energy_rotational = ps.kinetic_energy_rotational();
  row.contacts = st.contacts;
  row.max_overlap_ratio = st.max_overlap_ratio;
  const std::array<double, 4> extra{
      system_.potential_energy(), static_cast<double>(st.wall_contacts),
      static_cast<double>(st.rebuilds), static_cast<double>(st.pair_list_size)};
  series_.write(row, extra);
  if (tracked_) tracked_->write(system_.time(), ps);
}

void RunOutput::write_frame() {
  if (system_.step_count() == last_frame_step_) return;
  last_frame_step_ = system_.step_count();
  frames_.write(system_.time(), system_.particles());
}

std::filesystem::path RunOutput::write_checkpoint() {
  if (system_.step_count() == last_checkpoint_step_) return {};
  io::Checkpoint c;
  c.case_name = case_name_;
  c.index = next_checkpoint_index_;
  c.dem = system_.save_state();
  c.output.next_frame = frame_schedule_.next;
  c.output.next_series = series_schedule_.next;
  c.output.next_checkpoint = checkpoint_schedule_.next;
  c.output.frame_count = static_cast<std::int64_t>(frames_.next_frame());
  const std::filesystem::path path = checkpoints_.write(c);
  last_checkpoint_step_ = system_.step_count();
  ++next_checkpoint_index_;
  return path;
}

void RunOutput::write_summary(const std::string& text) {
  io::write_text_file_atomic(directory_ / "summary.txt", text);
}

}  // namespace tumble::app
