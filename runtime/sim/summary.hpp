#pragma once
// What a run is judged by: metrics, the scenario's success criteria, and the files of a
// run folder (log.csv, summary.json).
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "closed_loop.hpp"

namespace rtigen::sim {

struct Criterion {
  std::string name;    // e.g. "final_state_error", "max_control_violation", "obstacle 0"
  bool ok = false;
  std::string detail;  // one line for humans
};

struct Evaluation {
  bool success = false;  // completed and every criterion holds
  std::vector<Criterion> criteria;
  nlohmann::ordered_json summary;  // the contents of summary.json (keys in insertion order)
};

// A figure for a criterion's line ("%.4g").
std::string fmt(double v);

// The error of x against target, state by state, with the listed angle states wrapped to
// (-pi, pi].
std::vector<double> state_error(const double* x, const std::vector<double>& target,
                                const std::vector<int>& wrap);

Evaluation evaluate(const Scenario& sc, const Setup& setup, const RunOptions& opt,
                    const RunLog& log);

// log.csv: time, [independent,] states, controls (commanded, applied), estimates, solver
// status / QP status / QP iterations / KKT, and (timing) every phase's time in microseconds.
void write_csv(const RunLog& log, const std::string& path, bool timing = true);
void write_json(const nlohmann::ordered_json& j, const std::string& path);

// A run with an integer control (integer_summary.cpp): summary["integer"] (shifts, the
// fewest samples between two, the bang-bang fraction, the gap, the per-value output) and
// the criteria integer_dwell and integer_output_bounds; the log.csv columns.
void evaluate_integer(const Scenario& sc, const RunLog& log, nlohmann::ordered_json& summary,
                      std::vector<Criterion>& criteria);
void integer_csv_header(const IntegerLog& g, std::ostream& out);
void integer_csv_row(const IntegerLog& g, long k, std::ostream& out);
void write_text(const std::string& text, const std::string& path);

}  // namespace rtigen::sim
