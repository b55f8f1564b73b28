// The solver headers as a user reads them: the API only, every call documented, the
// constraint rows named from the model with their line, the MHE described as an MHE
// with y's layout; the struct in <p>_internal.h and still allocatable from <p>.h alone.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "cli_util.hpp"

namespace fs = std::filesystem;

namespace {

using rtigen_cli_test::slurp;

fs::path generate(const std::string& model) {
  fs::path out = fs::temp_directory_path() / ("rtigen_header_" + std::to_string(::getpid())) / model;
  fs::remove_all(out);
  std::string cmd = std::string(RTIGEN_EXE) + " -q " + RTIGEN_SOURCE_DIR + "/models/" + model +
                    ".rti -o " + out.string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return out;
}

int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (size_t k = s.find(what); k != std::string::npos; k = s.find(what, k + 1)) ++n;
  return n;
}

}  // namespace

TEST(KitHeader, TheNmpcHeaderIsTheDocumentedApiOnly) {
  fs::path out = generate("vehicle_nmpc");
  const std::string h = slurp(out / "vehicle_nmpc.h");
  // the API: 19 calls, each right after its comment
  const std::regex call(R"(\*/\n(const )?[a-z_]+ \*?vehicle_nmpc_[a-z_]+\([^;]*\);)");
  const auto n = std::distance(std::sregex_iterator(h.begin(), h.end(), call), std::sregex_iterator());
  EXPECT_EQ(n, 19);
  // no kernel internals: no struct members, no QP or integrator types
  EXPECT_EQ(h.find("struct vehicle_nmpc_solver {"), std::string::npos);
  EXPECT_EQ(h.find("vehicle_nmpc_qp"), std::string::npos);
  EXPECT_EQ(h.find("vehicle_nmpc_integrator"), std::string::npos);
  EXPECT_NE(h.find("#include \"vehicle_nmpc_internal.h\""), std::string::npos);
  // 19 documented calls, the statuses, the named rows and the plausibility of x0 and of the
  // references: a page a call at most, no internals
  EXPECT_LT(count(h, "\n"), 300);
  // the rows named from the model (`bound obstacle: ey ...`, `bound delta ...`), with lines
  EXPECT_NE(h.find("#define VEHICLE_NMPC_H_OBSTACLE 1 /* model/vehicle_nmpc.rti:33 */"),
            std::string::npos) << h;
  EXPECT_NE(h.find("#define VEHICLE_NMPC_H_DELTA 0 /* model/vehicle_nmpc.rti:30 */"), std::string::npos);
  EXPECT_NE(h.find("1 obstacle: soft  (model/vehicle_nmpc.rti:33)"), std::string::npos);
  // the statuses with their meaning, and each call's failure behaviour
  EXPECT_NE(h.find("VEHICLE_NMPC_QP_FAILED = 2"), std::string::npos);
  EXPECT_NE(h.find("x0[NX] the measured state"), std::string::npos);
  const std::string in = slurp(out / "vehicle_nmpc_internal.h");
  EXPECT_NE(in.find("struct vehicle_nmpc_solver {"), std::string::npos);
  EXPECT_NE(in.find("#error"), std::string::npos);  // not included on its own
}

TEST(KitHeader, TheMheHeaderDescribesTheEstimatorAndTheLayoutOfY) {
  fs::path out = generate("vehicle_estimator");
  const std::string h = slurp(out / "vehicle_est.h");
  EXPECT_NE(h.find("moving horizon estimator"), std::string::npos);
  EXPECT_EQ(h.find("NMPC"), std::string::npos);
  EXPECT_EQ(h.find("x_0 = x0"), std::string::npos);
  EXPECT_NE(h.find("x_0 is free"), std::string::npos);
  // y: imu (5), position (1), fz (4), wheels (4), steer (1) = NYN 15, each from its line
  EXPECT_NE(h.find("Layout of y (feedback's measurement, 15 values)"), std::string::npos);
  EXPECT_NE(h.find("y[0..4]: the `measure` of model/vehicle_estimator.rti:15 (5 values)"),
            std::string::npos);
  EXPECT_NE(h.find("y[14]: the `measure` of model/vehicle_estimator.rti:19 (1 value)"),
            std::string::npos);
  EXPECT_TRUE(std::regex_search(h, std::regex(R"(vehicle_est_feedback\(vehicle_est_solver \*s,\s+)"
                                              R"(const vehicle_est_real \*y,\s+const vehicle_est_real )"
                                              R"(\*u_applied,\s+vehicle_est_real \*x_est\);)")));
  EXPECT_NE(h.find("#define VEHICLE_EST_NUP 7"), std::string::npos);
}

TEST(KitHeader, ThePublicHeaderAloneAllocatesTheSolverInStrictC89) {
  fs::path out = generate("pendulum");
  std::ofstream(out / "user.c") << "#include \"pendulum_swingup.h\"\n"
                                   "static pendulum_swingup_solver s;\n"
                                   "int user(void) { return pendulum_swingup_init(&s) == "
                                   "PENDULUM_SWINGUP_SOLVED && sizeof s > 1000; }\n";
  std::string cmd = "gcc -std=c89 -pedantic-errors -Wall -Wextra -Werror -c " + (out / "user.c").string() +
                    " -o " + (out / "user.o").string();
  EXPECT_EQ(std::system(cmd.c_str()), 0);
}
