/// The case-file schema entry points: parse the TOML, read [run], [output], [dem] (in
/// dem_schema.cpp / dem_geometry_schema.cpp), [mesh] (mesh_schema.cpp), [fluid]
/// (fluid_schema.cpp) and [coupling] (coupling_schema.cpp), reject unknown top-level keys,
/// cross-check.
#include "config/case_schema.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <filesystem>
#include <limits>
#include <memory>

#include "config/coupling_schema.hpp"
#include "config/dem_schema.hpp"
#include "config/fluid_schema.hpp"
#include "config/key_tables.hpp"
#include "config/mesh_schema.hpp"
#include "config/toml_reader.hpp"
#include "core/error.hpp"

namespace tumble::config {

const KeyTable<RunParams>& run_keys() {
  static const KeyTable<RunParams> keys = {
      string_key("name", &RunParams::name, "case name (output file names, logs)"),
      number_key("t_end", &RunParams::t_end, Need::required, positive(),
                 "simulated end time [s] (>= dem.dt)"),
      number_key("progress_interval", &RunParams::progress_interval, Need::defaulted, positive(),
                 "wall-clock seconds between progress lines"),
      number_key("checkpoint_interval", &RunParams::checkpoint_interval, Need::defaulted,
                 non_negative(), "simulated seconds between checkpoints; 0 = none"),
      integer_key("max_unconverged_steps", &RunParams::max_unconverged_steps, Need::defaulted, 0,
                  std::numeric_limits<std::int64_t>::max(),
                  "fluid steps that may fail to converge before the run stops (exit 3)"),
  };
  return keys;
}

const KeyTable<OutputParams>& output_keys() {
  static const KeyTable<OutputParams> keys = {
      string_key("directory", &OutputParams::directory,
                 "output folder (tumble run -o DIR overrides it)"),
      number_key("frame_interval", &OutputParams::frame_interval, Need::defaulted, non_negative(),
                 "simulated seconds between XDMF/HDF5 frames; 0 = none"),
      number_key("series_interval", &OutputParams::series_interval, Need::defaulted, non_negative(),
                 "simulated seconds between CSV rows; 0 = every step"),
      bool_key("write_walls", &OutputParams::write_walls, "wall geometry in the XDMF output"),
  };
  return keys;
}

namespace {

CaseParams read_case(const std::shared_ptr<const toml::table>& root_table,
                     const std::string& file) {
  CaseParams p;
  p.source_file = file;
  ReadContext ctx{file, &p.key_lines};
  TableReader root(root_table.get(), "", 1, ctx);
  // Top-level keys first, so that a misspelt table name is reported as such.
  root.declare({"run", "output", "dem", "mesh", "fluid", "coupling"});
  root.finish();
  read_table(root.table("run"), run_keys(), p.run);
  read_table(root.table("output"), output_keys(), p.output);
  if (root.has("fluid") && !root.has("mesh"))
    root.fail("fluid", "a [fluid] needs a [mesh] table (the hexahedral mesh it is solved on)");
  // [dem] may be left out only by a case with a [mesh] (fluid only).
  p.has_dem = root.has("dem") || !root.has("mesh");
  if (p.has_dem) {
    TableReader dem = root.table("dem");
    schema::read_dem(dem, p.dem);
  }
  if (root.has("mesh")) {
    TableReader mesh = root.table("mesh");
    p.mesh = schema::read_mesh(mesh);
  }
  if (root.has("fluid")) {
    TableReader fluid = root.table("fluid");
    p.fluid = schema::read_fluid(fluid);
  }

  if (root.has("coupling") && !p.coupled())
    root.fail("coupling",
              "a [coupling] table needs [dem], [mesh] and [fluid] (the particles, the fluid "
              "mesh and the fluid they are coupled with)");
  if (p.coupled()) {
    TableReader coupling = root.table("coupling");
    p.coupling = schema::read_coupling(coupling);
    schema::finish_coupled_case(p);
  }

  if (p.has_dem && p.run.t_end < p.dem.dt)
    throw core::InputError(file, p.line_of("run.t_end"), "run.t_end",
                           fmt::format("the end time {} s is shorter than one DEM step "
                                       "dem.dt = {} s",
                                       p.run.t_end, p.dem.dt));
  // Last, so that every other error of the case comes first (the solver tables were read by
  // the app layer, after the schema, before).
  if (p.fluid) schema::read_solver_tables(*p.fluid, *root_table);
  return p;
}

core::InputError syntax_error(const toml::parse_error& e, const std::string& file) {
  return core::InputError(file, static_cast<int>(e.source().begin.line), "",
                          "TOML syntax error: " + std::string(e.description()));
}

}  // namespace

CaseParams parse_case(std::string_view text, const std::string& source_file) {
  auto table = std::make_shared<toml::table>();
  try {
    *table = toml::parse(text, std::string_view(source_file));
  } catch (const toml::parse_error& e) {
    throw syntax_error(e, source_file);
  }
  return read_case(table, source_file);
}

CaseParams load_case(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw core::InputError(path, 0, "", "cannot open the case file (no such regular file)");
  auto table = std::make_shared<toml::table>();
  try {
    *table = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw syntax_error(e, path);
  }
  return read_case(table, path);
}

}  // namespace tumble::config
