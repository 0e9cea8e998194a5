/// CSV time-series writers (see csv_writers.hpp).
#include "io/csv_writers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <unordered_map>

#include "core/error.hpp"
#include "io/output_files.hpp"

namespace tumble::io {

namespace fs = std::filesystem;

namespace {

// 17 significant digits: enough for any double to read back to the same value.
void append_number(std::string& line, double v) {
  fmt::format_to(std::back_inserter(line), ",{:.17g}", v);
}

void append_vec(std::string& line, const core::Vec3& v) {
  append_number(line, v.x);
  append_number(line, v.y);
  append_number(line, v.z);
}

/// Checked column names of a series: the fixed ones, then `extra`.
std::vector<std::string> series_columns(std::vector<std::string> extra) {
  std::vector<std::string> columns{"time", "kinetic_energy_translational",
                                   "kinetic_energy_rotational", "contacts", "max_overlap_ratio"};
  for (std::string& name : extra) {
    if (name.empty() || name.find_first_of(",\"\r\n") != std::string::npos) {
      throw core::Error(fmt::format("series output: invalid column name '{}'", name));
    }
    if (std::find(columns.begin(), columns.end(), name) != columns.end()) {
      throw core::Error(fmt::format("series output: column '{}' registered twice", name));
    }
    columns.push_back(std::move(name));
  }
  return columns;
}
constexpr std::size_t kFixedSeriesColumns = 5;

/// Opens `path` for the rows after `header`: resumed when `at` is given and the file exists
/// (rows = rows kept), else created with the header (rows = 0).
CsvFile open_rows(const fs::path& path, const std::string& header, const ResumeAt* at,
                  std::size_t& rows) {
  if (at) {
    const long kept = resume_csv(path, header, *at);
    if (kept >= 0) {
      rows = static_cast<std::size_t>(kept);
      return CsvFile(path, CsvFile::Mode::append);
    }
  }
  CsvFile file(path);
  file.write_line(header);
  rows = 0;
  return file;
}

constexpr const char* kTrackedHeader = "time,id,x,y,z,vx,vy,vz,wx,wy,wz,fx,fy,fz";

}  // namespace

long resume_csv(const fs::path& path, const std::string& header, ResumeAt at) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return -1;
  const std::string text = read_file_to_resume(path);
  const std::size_t eol = text.find('\n');
  if (eol == std::string::npos || text.compare(0, eol, header) != 0) {
    throw core::Error(
        fmt::format("cannot resume '{}': its header is not '{}' (were the output columns changed?)",
                    path.string(), header));
  }
  std::size_t keep = eol + 1;
  long rows = 0;
  while (keep < text.size()) {
    const std::size_t end = text.find('\n', keep);
    if (end == std::string::npos) break;  // a torn last line
    const char* first = text.data() + keep;
    char* stop = nullptr;
    const double t = std::strtod(first, &stop);
    if (stop == first || (*stop != ',' && *stop != '\n')) {
      throw core::Error(fmt::format("cannot resume '{}': line {} does not start with a time",
                                    path.string(), rows + 2));
    }
    if (!(t <= at.time)) break;
    keep = end + 1;
    ++rows;
  }
  if (keep < text.size()) {
    fs::resize_file(path, keep, ec);
    if (ec) throw core::Error(fmt::format("cannot truncate '{}': {}", path.string(), ec.message()));
  }
  return rows;
}

CsvFile::CsvFile(const fs::path& path, Mode mode)
    : path_(path), file_(std::fopen(path.c_str(), mode == Mode::append ? "a" : "w")) {
  if (!file_) {
    throw core::Error(fmt::format("cannot {} '{}': {}",
                                  mode == Mode::append ? "append to" : "create", path.string(),
                                  std::strerror(errno)));
  }
}

void CsvFile::write_line(const std::string& line) {
  std::FILE* f = file_.get();
  if (std::fwrite(line.data(), 1, line.size(), f) != line.size() || std::fputc('\n', f) == EOF ||
      std::fflush(f) != 0) {
    throw core::Error(
        fmt::format("cannot write to '{}': {}", path_.string(), std::strerror(errno)));
  }
}

// ---- SeriesWriter

SeriesWriter::SeriesWriter(const fs::path& path, std::vector<std::string> extra_columns)
    : SeriesWriter(path, std::move(extra_columns), nullptr) {}

SeriesWriter::SeriesWriter(const fs::path& path, std::vector<std::string> extra_columns,
                           ResumeAt at)
    : SeriesWriter(path, std::move(extra_columns), &at) {}

SeriesWriter::SeriesWriter(const fs::path& path, std::vector<std::string> extra_columns,
                           const ResumeAt* at)
    : columns_(series_columns(std::move(extra_columns))),
      extra_count_(columns_.size() - kFixedSeriesColumns),
      file_(open_rows(path, fmt::format("{}", fmt::join(columns_, ",")), at, rows_)) {}

void SeriesWriter::write(const SeriesRow& row, std::span<const double> extra) {
  if (extra.size() != extra_count_) {
    throw core::Error(fmt::format("series output: {} extra values given, {} columns registered",
                                  extra.size(), extra_count_));
  }
  std::string line = fmt::format("{:.17g}", row.time);
  append_number(line, row.kinetic_energy_translational);
  append_number(line, row.kinetic_energy_rotational);
  fmt::format_to(std::back_inserter(line), ",{}", row.contacts);
  append_number(line, row.max_overlap_ratio);
  for (double v : extra) append_number(line, v);
  file_.write_line(line);
  ++rows_;
}

// ---- TrackedParticlesWriter

TrackedParticlesWriter::TrackedParticlesWriter(const fs::path& path, std::span<const long> ids,
                                               const dem::ParticleSet& particles)
    : TrackedParticlesWriter(path, ids, particles, nullptr) {}

TrackedParticlesWriter::TrackedParticlesWriter(const fs::path& path, std::span<const long> ids,
                                               const dem::ParticleSet& particles, ResumeAt at)
    : TrackedParticlesWriter(path, ids, particles, &at) {}

TrackedParticlesWriter::TrackedParticlesWriter(const fs::path& path, std::span<const long> ids,
                                               const dem::ParticleSet& particles,
                                               const ResumeAt* at) {
  std::unordered_map<std::int64_t, std::size_t> where;
  where.reserve(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i) where.emplace(particles.id[i], i);
  for (long id : ids) {
    const auto it = where.find(id);
    if (it == where.end()) {
      throw core::Error(fmt::format("tracked particle id {} does not exist ({} particles)", id,
                                    particles.size()));
    }
    if (std::find(ids_.begin(), ids_.end(), id) != ids_.end()) {
      throw core::Error(fmt::format("tracked particle id {} is listed twice", id));
    }
    ids_.push_back(id);
    index_.push_back(it->second);
  }
  std::size_t rows = 0;
  file_ = std::make_unique<CsvFile>(open_rows(path, kTrackedHeader, at, rows));
}

void TrackedParticlesWriter::locate(const dem::ParticleSet& p) {
  bool stale = false;
  for (std::size_t k = 0; k < ids_.size(); ++k) {
    stale = stale || index_[k] >= p.size() || p.id[index_[k]] != ids_[k];
  }
  if (!stale) return;
  std::unordered_map<std::int64_t, std::size_t> where;
  where.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) where.emplace(p.id[i], i);
  for (std::size_t k = 0; k < ids_.size(); ++k) {
    const auto it = where.find(ids_[k]);
    if (it == where.end()) {
      throw core::Error(fmt::format("tracked particle id {} no longer exists", ids_[k]));
    }
    index_[k] = it->second;
  }
}

void TrackedParticlesWriter::write(double time, const dem::ParticleSet& p) {
  locate(p);
  std::string block;
  for (std::size_t k = 0; k < ids_.size(); ++k) {
    const std::size_t i = index_[k];
    std::string line = fmt::format("{:.17g},{}", time, ids_[k]);
    append_vec(line, p.position[i]);
    append_vec(line, p.velocity[i]);
    append_vec(line, p.omega[i]);
    append_vec(line, p.force[i]);
    if (k + 1 < ids_.size()) line += '\n';
    block += line;
  }
  if (!ids_.empty()) file_->write_line(block);  // one write + flush for all rows of this time
}

}  // namespace tumble::io
