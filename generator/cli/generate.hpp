#pragma once
// The generator's pipeline behind the `rtigen` command: parse, emit every unit in
// memory, then write the files and report.json.
#include <map>
#include <ostream>
#include <string>

namespace rtigen::cli {

struct IntegratorChoice {
  std::string method = "gl1";
  int steps = 2;
  int newton = 2;
  double interval = 0.05;
  bool openmp = false;
};

struct Options {
  std::string model_file;
  std::string out_dir;
  std::map<std::string, double> overrides;  // -D NAME=VALUE
  IntegratorChoice integrator;
  bool quiet = false;
};

// Returns the exit status (0). Throws dsl::Error for errors in the model file and
// std::exception for anything else; in both cases no file has been written.
int generate(const Options& opt, std::ostream& out, std::ostream& err);

}  // namespace rtigen::cli
