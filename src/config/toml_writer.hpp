/// TOML text of values, for the effective configuration (effective_config.cpp) and the solver
/// tables written back as given (fluid_schema.cpp). Numbers are written in the shortest form
/// that reads back to the same double, always with a '.' or an exponent so that they read as
/// floats; strings with TOML escapes. Internal to config/.
#pragma once

#include <toml++/toml.h>

#include <string>
#include <string_view>

#include "core/enum_names.hpp"
#include "core/vec3.hpp"

namespace tumble::config::toml_text {

std::string num(double v);
std::string str(const std::string& s);
std::string vec(const core::Vec3& v);
std::string boolean(bool b);

/// The quoted case-file spelling of an enum value.
template <core::NamedEnum E>
std::string name(E e) {
  return str(std::string(core::to_string(e)));
}

/// A TOML key: bare when it can be, quoted otherwise.
std::string key(std::string_view k);

/// A parsed table under its full path `path`: "\n[path]\n", its values ("key = value\n", in
/// the table's (sorted) key order), then each sub-table the same way.
std::string table_text(const toml::table& t, const std::string& path);

}  // namespace tumble::config::toml_text
