#pragma once
// `rtigen-sim --set KEY=VALUE`: a change to the parsed scenario table before it is read,
// so an override meets the same checks and errors as the file. KEY is a dotted path with
// indices into arrays and arrays of tables ("noise.dropout", "obstacle[1].width",
// "param_profile[0].value[1]"); VALUE is a TOML value ("0.3", "[1, 2]", "true", "\"x\""),
// or a bare word taken as a string. Missing tables and keys are created (an unknown key
// is then reported by the loader); an array index must exist.
#include <string>
#include <vector>
#include <toml++/toml.h>

namespace rtigen::sim {

// The source path of every node an override puts in: "--set KEY=VALUE" (messages name it
// instead of a line of the file).
std::string override_origin(const std::string& assignment);

// Applies "KEY=VALUE" assignments in order. Throws ScenarioError naming the assignment.
void apply_overrides(toml::table& root, const std::vector<std::string>& assignments);

}  // namespace rtigen::sim
