#pragma once
// The generated folder as a build kit: per solver an example (example_<solver>.c, a
// closed loop of the solver on its own model integrated with a plain RK4), and for the
// folder a README.md, a CMakeLists.txt and a plain Makefile that build it from the
// folder alone (host or cross compiler). See docs/generated_c.md.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "emit/model_emitter.hpp"
#include "emit/solver_layout.hpp"

namespace rtigen::emit {

std::string example_source(const SolverLayout& L);

// README.md, CMakeLists.txt and Makefile of the folder, from its report.json content
// (models, solvers, files) before the kit files are added to it.
std::vector<GeneratedFile> kit_files(const nlohmann::json& report);

}  // namespace rtigen::emit
