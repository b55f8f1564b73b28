#include "cli/generate.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "dsl/frontend.hpp"
#include "emit/integrator_emitter.hpp"
#include "emit/model_emitter.hpp"
#include "emit/solver_emitter.hpp"
#include "kernels/kernel_registry.hpp"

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

void write_file(const fs::path& path, const std::string& content) {
  std::ofstream f(path, std::ios::binary);
  f << content;
  if (!f) throw std::runtime_error("cannot write " + path.string());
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

  std::vector<emit::GeneratedFile> files;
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
    jm["functions"] = functions_json(unit.functions);
    jm["integrator"] = nlohmann::json::parse(iu.report.json());
    report["models"].push_back(jm);
  }
  report["solvers"] = nlohmann::json::array();
  for (const ocp::Problem& P : program.problems) {
    emit::SolverUnit unit = emit::solver_unit(P);
    files.insert(files.end(), unit.files.begin(), unit.files.end());
    report["solvers"].push_back(unit.report);
  }
  // Top-level dimensions of the first model, the figures most users look for.
  const model::Model& first = program.models.front();
  report["nx"] = first.nx();
  report["nu"] = first.nu();
  report["np"] = first.np();
  files.push_back({"rtigen_interface.h", std::string(kernels::source("rtigen_interface.h"))});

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
          << js["integrator_steps"] << " steps\n";
  }
  return 0;
}

}  // namespace rtigen::cli
