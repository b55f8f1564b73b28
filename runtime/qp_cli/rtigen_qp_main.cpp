// rtigen-qp FILE.qp: solve a QP in the Maros-Meszaros text format with rtigen's dense
// solver and print one JSON object. Exit 0 solved, 1 not solved, 2 unreadable/malformed.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "mm_reader.hpp"
#include "qp_driver.hpp"
#include "qp_report.hpp"
#include "version/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Solve a dense QP (Maros-Meszaros text format) with rtigen's dual active-set solver"};
  app.set_version_flag("--version", "rtigen-qp " + rtigen::version_string());
  std::string file;
  bool ipm = false, no_fallback = false;
  int max_iter = 0;
  app.add_option("file", file, "problem file (.qp)")->required();
  app.add_flag("--ipm", ipm, "use the interior-point method only");
  app.add_flag("--no-fallback", no_fallback, "do not fall back to the interior-point method");
  app.add_option("--max-iter", max_iter, "iteration cap (0: default)")->check(CLI::NonNegativeNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  rtigen::qp::MarosMeszarosProblem prob;
  try {
    prob = rtigen::qp::read_maros_meszaros(file);
  } catch (const rtigen::qp::ParseError& e) {
    std::cerr << "rtigen-qp: " << e.what() << "\n";  // FILE:LINE: what
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rtigen-qp: " << file << ": cannot read: " << e.what() << "\n";
    return 2;
  }
  try {
    rtigen::qp::DenseSolveOptions opt;
    opt.force_ipm = ipm;
    opt.allow_fallback = !no_fallback;
    opt.max_iter = max_iter;
    auto r = rtigen::qp::solve_dense(prob, opt);
    std::cout << rtigen::qp::result_json(prob, r) << "\n";
    return r.status == RTI_QP_SOLVED ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "rtigen-qp: " << file << ": " << e.what() << "\n";
    return 1;
  }
}
