// rtigen: reads a model file, generates C for every model (and, from the OCP and MHE
// blocks, their solvers) into the output folder, and writes report.json.
//
// Exit status: 0 on success, 2 for any error in the input or the arguments (with a
// file:line:col diagnostic for the DSL). Nothing is written unless every stage succeeded.
#include <CLI/CLI.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "cli/generate.hpp"
#include "diagnostics/error.hpp"
#include "emit/memory_guard.hpp"
#include "version/version.hpp"

namespace fs = std::filesystem;

namespace {

// "-D name=value": an override of a `const` in the model file.
bool parse_define(const std::string& text, std::map<std::string, double>& out, std::string& err) {
  size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    err = "expected NAME=VALUE, got '" + text + "'";
    return false;
  }
  std::string name = text.substr(0, eq), value = text.substr(eq + 1);
  char* end = nullptr;
  double v = std::strtod(value.c_str(), &end);
  if (value.empty() || *end != '\0' || !std::isfinite(v)) {
    err = "the value of " + name + " is not a finite number: '" + value + "'";
    return false;
  }
  out[name] = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "rtigen: generates allocation-free C89 model functions, integrators and real-time\n"
      "iteration NMPC/MHE solvers from a model file (.rti)."};
  app.set_version_flag("--version", "rtigen " + rtigen::version_string());
  rtigen::cli::Options opt;
  std::vector<std::string> defines;
  app.add_option("model", opt.model_file, "model file (.rti)")->required();
  app.add_option("-o,--out", opt.out_dir, "output folder (created if missing)")->required();
  app.add_option("-D,--define", defines, "override a const of the model file: NAME=VALUE");
  app.add_option("--integrator", opt.integrator.method,
                 "method of the standalone integrator <model>_integrator.{h,c}: gl1, gl2, "
                 "radau3 or rk4 (an ocp/mhe block chooses its own)")
      ->check(CLI::IsMember({"gl1", "gl2", "radau3", "rk4"}));
  app.add_option("--steps", opt.integrator.steps, "integrator steps per interval")
      ->check(CLI::Range(1, 1000));
  app.add_option("--newton", opt.integrator.newton, "Newton iterations per step")
      ->check(CLI::Range(1, 100));
  app.add_option("--interval", opt.integrator.interval, "interval length of the standalone "
                 "integrator, in the model's independent variable")
      ->check(CLI::PositiveNumber);
  app.add_option("--intervals", opt.integrator.intervals,
                 "intervals of the standalone multiple-shooting call")
      ->check(CLI::Range(1, 100000));
  std::string precision;
  app.add_option("--precision", precision,
                 "real type of the generated code, for every model and solver of the file: "
                 "double or single (float arithmetic only); default: each block's "
                 "`precision` statement, else double")
      ->check(CLI::IsMember({"double", "single"}));
  std::string max_memory = "64M";
  app.add_option("--max-memory", max_memory,
                 "largest solver struct to generate, in bytes with an optional k, M or G "
                 "(powers of 1024), on a 64-bit host; a larger solver is an error at the "
                 "statement that drives its size; 0: no limit (default 64M)");
  int threads_max = 0;
  app.add_option("--threads-max", threads_max,
                 "most threads a solver's preparation runs (set_threads asks for more: this "
                 "many); each takes one integrator scratch in the solver's struct. Default 2; "
                 "1 for a single-core target")
      ->check(CLI::Range(1, 256));
  bool no_openmp = false;
  app.add_flag("--no-openmp", no_openmp,
               "no OpenMP pragmas over the shooting intervals of the standalone integrator "
               "<model>_integrator.c (a solver's preparation is parallel only when compiled "
               "with OpenMP; on a single-core MCU --threads-max 1 saves the other threads' "
               "scratch)");
  app.add_flag("-q,--quiet", opt.quiet, "print no report");
  bool no_commit = false;
  app.add_flag("--stamp-without-commit", no_commit,
               "leave the git commit out of the files' stamp (the version number stays)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  opt.integrator.openmp = !no_openmp;
  if (max_memory == "0") {
    opt.max_memory = 0;
  } else if (!rtigen::emit::parse_byte_count(max_memory, opt.max_memory)) {
    std::cerr << "rtigen: error: --max-memory expects a byte count such as 64M, 512k or "
                 "1000000, got '" << max_memory << "'\n";
    return 2;
  }
  if (!precision.empty()) opt.precision = rtigen::model::parse_precision(precision);
  opt.stamp_commit = !no_commit;
  if (threads_max > 0) opt.threads_max = threads_max;
  for (const std::string& d : defines) {
    std::string err;
    if (!parse_define(d, opt.overrides, err)) {
      std::cerr << "rtigen: error: -D " << err << "\n";
      return 2;
    }
  }
  try {
    return rtigen::cli::generate(opt, std::cout, std::cerr);
  } catch (rtigen::diag::Error& e) {
    // the emitters' errors (a solver too large, ...) come after the front end, which
    // attaches the source line to its own: read it here
    if (e.source_line.empty() && e.loc.line > 0) {
      std::ifstream f(e.loc.file, std::ios::binary);
      std::string line;
      for (int k = 0; k < e.loc.line && std::getline(f, line); ++k) {
      }
      if (f) e.source_line = line;
    }
    std::cerr << rtigen::diag::format_diagnostic(e);
    return 2;
  } catch (const std::exception& e) {
    std::cerr << opt.model_file << ": error: " << e.what() << "\n";
    return 2;
  }
}
