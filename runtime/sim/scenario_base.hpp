#pragma once
// `[scenario] base = "other.toml"`: a scenario written as the changes to another one (a
// fault case of the paper's scenario is its [[fault]] table and a name). The base file's
// tables come first, this file's replace them key by key (tables merge, every other value,
// arrays of tables too, is replaced); bases may nest (8 deep at most). Messages of a value
// from a base name the base file and line.
#include <string>
#include <toml++/toml.h>

namespace rtigen::sim {

// Applies root's base, if it has one, in place; false if it has none. `file` is the path
// root was read from (a relative base is relative to its folder). Throws ScenarioError.
bool apply_base(toml::table& root, const std::string& file, int depth = 0);

}  // namespace rtigen::sim
