/// KeySource: where the keys of an input file came from, for error messages of the modules
/// that check their settings after they are read (dem::make_initial_particles): the file as
/// given and the line of every key and table read, by key path ("dem.materials[1].density",
/// "dem.fill[0]"). Filled by config::load_case (config::CaseParams is one); empty for
/// settings built in code. No TOML here.
#pragma once

#include <map>
#include <string>

namespace tumble::core {

struct KeySource {
  std::string source_file;               ///< path of the input file as given
  std::map<std::string, int> key_lines;  ///< key path -> line (1-based)

  /// Line of a key path, or 0 when unknown.
  int line_of(const std::string& key_path) const {
    const auto it = key_lines.find(key_path);
    return it == key_lines.end() ? 0 : it->second;
  }
};

}  // namespace tumble::core
