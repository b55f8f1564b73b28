#pragma once
// The generator's pipeline behind the `rtigen` command: parse, emit every unit in
// memory, then write the files and report.json.
#include <map>
#include <optional>
#include <ostream>
#include <string>

#include "model/precision.hpp"

namespace rtigen::cli {

// The standalone integrator unit <m>_integrator.{h,c} written beside every model.
struct IntegratorChoice {
  std::string method = "gl1";
  int steps = 2;
  int newton = 2;
  double interval = 0.05;  // in the model's independent variable
  int intervals = 20;      // N of the multiple-shooting call
  bool openmp = true;      // (#ifdef _OPENMP) pragmas over the intervals
};

struct Options {
  std::string model_file;
  std::string out_dir;
  std::map<std::string, double> overrides;  // -D NAME=VALUE
  IntegratorChoice integrator;
  // --precision: the real type of every model and solver of the file; unset, each block's
  // own `precision` statement (default double)
  std::optional<model::Precision> precision;
  // --threads-max: the most threads a solver's preparation runs (one integrator scratch
  // each in its struct); unset: 2
  std::optional<int> threads_max;
  bool quiet = false;
  // --max-memory: the largest solver struct (bytes, 64-bit host) generated; a larger one
  // is refused with an error at the statement that drives its size (0: no limit)
  long max_memory = 64L << 20;
  // false: the stamp and report.json carry the version number without the git commit,
  // so that a new commit leaves the generated files (and what compiles them) unchanged
  bool stamp_commit = true;
};

// Returns the exit status (0). Throws diag::Error for errors in the model file and
// std::exception for anything else; in both cases no file has been written.
int generate(const Options& opt, std::ostream& out, std::ostream& err);

}  // namespace rtigen::cli
