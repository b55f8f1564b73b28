#include "cli/generate.hpp"

#include <charconv>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "cli/provenance.hpp"
#include "diagnostics/error.hpp"
#include "dsl/frontend.hpp"
#include "emit/integrator_emitter.hpp"
#include "emit/kit_emitter.hpp"
#include "emit/memory_guard.hpp"
#include "emit/model_emitter.hpp"
#include "emit/solver_emitter.hpp"
#include "kernels/kernel_registry.hpp"
#include "version/version.hpp"

namespace rtigen::cli {

namespace fs = std::filesystem;

namespace {

nlohmann::json functions_json(const std::vector<emit::EmittedModelFunctions::Entry>& fns) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& f : fns)
    a.push_back({{"name", f.name},
                 {"ops", f.ops.total()},
                 {"add", f.ops.add},
                 {"mul", f.ops.mul},
                 {"div", f.ops.div},
                 {"fun", f.ops.fun}});
  return a;
}

// Writes `content` unless the file already holds exactly it: an unchanged file keeps its
// time stamp, so a build that regenerates does not recompile what did not change.
void write_file(const fs::path& path, const std::string& content) {
  {
    std::ifstream old(path, std::ios::binary);
    if (old) {
      std::string bytes((std::istreambuf_iterator<char>(old)), std::istreambuf_iterator<char>());
      if (bytes == content) return;
    }
  }
  fs::create_directories(path.parent_path());
  std::ofstream f(path, std::ios::binary);
  f << content;
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

// The shortest text that reads back as the same double.
std::string shortest(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// The options that shape the output, as the command line would give them (defaults
// included), in a fixed order: the stamp and report.json say exactly how to redo a run.
std::string options_text(const Options& opt) {
  const IntegratorChoice& i = opt.integrator;
  std::string s = "--integrator " + i.method + " --steps " + std::to_string(i.steps) + " --newton " +
                  std::to_string(i.newton) + " --interval " + shortest(i.interval) +
                  " --intervals " + std::to_string(i.intervals) + (i.openmp ? "" : " --no-openmp");
  for (const auto& [name, value] : opt.overrides) s += " -D " + name + "=" + shortest(value);
  return s;
}

// The user's C files of the model's external functions into the kit (under their own
// names) and into the report, for the kit's build.
void add_externals(const model::Model& m, nlohmann::json& jm, std::vector<emit::GeneratedFile>& files) {
  jm["externals"] = nlohmann::json::array();
  for (const model::Model::External& x : m.externals) {
    const std::string base = fs::path(x.file).filename().string();
    std::ifstream in(x.file, std::ios::binary);
    if (!in) throw dsl::Error(x.loc, "cannot read the external function's C file '" + x.file + "'");
    std::ostringstream text;
    text << in.rdbuf();
    bool have = false;
    for (const emit::GeneratedFile& f : files)
      if (f.name == base) {
        if (f.content != text.str())
          throw dsl::Error(x.loc, "two different C files are named '" + base + "' in the kit");
        have = true;
      }
    if (!have) files.push_back({base, text.str()});
    jm["externals"].push_back({{"name", x.name}, {"file", base},
                               {"c_name", m.graph->external_data(x.index).name}});
  }
}

// The model sources with paths relative to the model file's folder (an include from
// outside it keeps only its file name), for the hash and the kit's copy under model/.
std::vector<NamedText> relative_sources(const dsl::Program& program) {
  std::vector<NamedText> out;
  if (program.sources.empty()) return out;
  const fs::path top = fs::path(program.sources.front().path).parent_path();
  for (const dsl::Program::Source& s : program.sources) {
    fs::path rel = fs::path(s.path).lexically_relative(top);
    if (rel.empty() || *rel.begin() == "..") rel = fs::path(s.path).filename();
    out.push_back({rel.generic_string(), s.text});
  }
  return out;
}

}  // namespace

int generate(const Options& opt, std::ostream& out, std::ostream& err) {
  (void)err;
  auto t0 = std::chrono::steady_clock::now();
  dsl::Program program = dsl::parse_file(opt.model_file, opt.overrides);
  if (program.models.empty())
    throw std::runtime_error("the file defines no model");
  if (opt.precision) {
    for (model::Model& m : program.models) m.precision = *opt.precision;
    for (ocp::Problem& P : program.problems) P.precision = *opt.precision;
  }
  if (opt.threads_max)
    for (ocp::Problem& P : program.problems) P.threads_max = *opt.threads_max;

  std::vector<emit::GeneratedFile> files, user_files;  // user_files: copied as they are
  nlohmann::json report;
  report["generator"] = "rtigen";
  report["source"] = fs::path(opt.model_file).filename().string();
  report["models"] = nlohmann::json::array();
  for (const model::Model& m : program.models) {
    emit::UnitReport unit = emit::model_unit(m);
    files.insert(files.end(), unit.files.begin(), unit.files.end());
    long f_ops = 0, f_jac_ops = 0;
    for (const auto& f : unit.functions) {
      if (f.name == m.name + "_f") f_ops = f.ops.total();
      if (f.name == m.name + "_f_jac") f_jac_ops = f.ops.total();
    }
    emit::IntegratorOptions io;
    io.method = *emit::parse_integrator_method(opt.integrator.method);
    io.steps = opt.integrator.steps;
    io.newton = opt.integrator.newton;
    io.interval_length = opt.integrator.interval;
    io.intervals = opt.integrator.intervals;
    io.openmp = opt.integrator.openmp;
    io.precision = m.precision;
    if (io.method == emit::IntegratorMethod::RK4 && m.nz() > 0)
      throw diag::Error(m.algebraics[0].loc, "model '" + m.name + "' has algebraic states (a DAE): "
                        "generate it with an implicit integrator (--integrator gl1, gl2 or radau3)");
    emit::IntegratorUnit iu = emit::emit_integrator_unit(m, io, f_ops, f_jac_ops);
    for (const auto& f : iu.files) files.push_back({f.name, f.text});
    nlohmann::json jm;
    jm["name"] = m.name;
    jm["nx"] = m.nx();
    jm["nu"] = m.nu();
    jm["np"] = m.np();
    jm["outputs"] = nlohmann::json::object();
    for (const model::Output& o : m.outputs) jm["outputs"][o.name] = o.values.size();
    jm["independent"] = m.independent ? m.independent->name : "t";
    jm["precision"] = model::precision_name(m.precision);
    jm["graph_nodes"] = m.graph->size();
    add_externals(m, jm, user_files);
    jm["functions"] = functions_json(unit.functions);
    jm["integrator"] = nlohmann::json::parse(iu.report.json());
    report["models"].push_back(jm);
  }
  report["solvers"] = nlohmann::json::array();
  for (const ocp::Problem& P : program.problems) {
    emit::SolverUnit unit =
        emit::solver_unit(P, fs::path(opt.model_file).parent_path().string(), opt.max_memory);
    files.insert(files.end(), unit.files.begin(), unit.files.end());
    report["solvers"].push_back(unit.report);
  }
  // Top-level dimensions of the first model, the figures most users look for.
  const model::Model& first = program.models.front();
  report["nx"] = first.nx();
  report["nu"] = first.nu();
  report["np"] = first.np();
  files.push_back({"rtigen_interface.h", std::string(kernels::source("rtigen_interface.h"))});
  for (emit::GeneratedFile& f : emit::kit_files(report)) files.push_back(std::move(f));

  const std::vector<NamedText> sources = relative_sources(program);
  Provenance prov;
  prov.version = opt.stamp_commit ? version_string() : version_number();
  prov.source = report["source"];
  prov.source_hash = hex64(sources_hash(sources));
  prov.options = options_text(opt);
  stamp_files(files, prov);
  files.insert(files.end(), user_files.begin(), user_files.end());
  nlohmann::json src = nlohmann::json::array();
  for (const NamedText& s : sources) {
    files.push_back({"model/" + s.path, s.text});  // the model as read, byte for byte
    src.push_back({{"path", s.path}, {"fnv1a64", hex64(fnv1a64(s.text))}});
  }
  report["rtigen"] = {{"version", version_number()},
                      {"git_commit", opt.stamp_commit ? git_commit() : std::string()},
                      {"options", prov.options},
                      {"sources_fnv1a64", prov.source_hash},
                      {"sources", src},
                      {"stamp", stamp_text(prov)}};

  fs::create_directories(opt.out_dir);
  nlohmann::json names = nlohmann::json::array();
  for (const emit::GeneratedFile& f : files) {
    write_file(fs::path(opt.out_dir) / f.name, f.content);
    names.push_back(f.name);
  }
  report["files"] = names;
  write_file(fs::path(opt.out_dir) / "report.json", report.dump(2) + "\n");

  double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!opt.quiet) {
    out << "rtigen: " << opt.model_file << " -> " << opt.out_dir << " (" << ms << " ms)\n";
    for (const auto& jm : report["models"]) {
      out << "  model " << jm["name"].get<std::string>() << ": nx=" << jm["nx"] << " nu=" << jm["nu"]
          << " np=" << jm["np"] << ", " << jm["graph_nodes"] << " graph nodes\n";
      for (const auto& f : jm["functions"])
        out << "    " << f["name"].get<std::string>() << ": " << f["ops"] << " ops\n";
    }
    for (const auto& js : report["solvers"])
      out << "  solver " << js["name"].get<std::string>() << " (" << js["kind"].get<std::string>()
          << "): N=" << js["N"] << ", QP " << js["qp_variables"] << " variables x " << js["qp_rows"]
          << " rows, integrator " << js["integrator"].get<std::string>() << " ("
          << js["integrator_stages"] << " stage(s), order " << js["integrator_order"] << ") x"
          << js["integrator_steps"] << " steps, memory "
          << emit::human_bytes(js["memory_bytes"].get<long>()) << "\n";
  }
  return 0;
}

}  // namespace rtigen::cli
