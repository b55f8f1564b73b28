// The QP kernels are C89 for host and Cortex-M7, and use no heap.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace {

const char* kFiles[] = {"qp_common.c", "qp_dense.c", "qp_ipm.c"};
std::string kdir() { return std::string(RTIGEN_SOURCE_DIR) + "/generator/kernels"; }

int compile(const std::string& cc, const std::string& flags, const std::string& file) {
  std::string cmd = cc + " " + flags + " -I" + kdir() + " -c " + kdir() + "/" + file +
                    " -o " + std::string(RTIGEN_BINARY_DIR) + "/qp_c89_check.o 2>&1";
  return std::system(cmd.c_str());
}

TEST(QpKernelsC89, HostGcc) {
  for (const char* f : kFiles)
    EXPECT_EQ(compile("gcc", "-std=c89 -pedantic-errors -Wall -Wextra -Werror", f), 0) << f;
  EXPECT_EQ(compile("gcc", "-std=c89 -pedantic-errors -Wall -Wextra -Werror -DRTI_SINGLE", "qp_dense.c"), 0);
}

TEST(QpKernelsC89, ArmNoneEabi) {
  if (std::system("arm-none-eabi-gcc --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "arm-none-eabi-gcc missing";
  for (const char* f : kFiles)
    EXPECT_EQ(compile("arm-none-eabi-gcc",
                      "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb -std=c89 -pedantic-errors -Werror",
                      f), 0) << f;
}

TEST(QpKernelsC89, NoHeapNoStdio) {
  const char* all[] = {"qp_common.c",  "qp_dense.c",  "qp_ipm.c",
                       "qp_common.h",  "qp_dense.h",  "qp_ipm.h",
                       "qp_dense/qp_factor_update.c", "qp_dense/qp_active_set.c",
                       "qp_dense/qp_cholesky.c",      "qp_dense/qp_factor.c",
                       "qp_dense/qp_reduced.c"};
  for (const char* f : all) {
    std::ifstream in(kdir() + "/" + f);
    ASSERT_TRUE(in) << f;
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string s = ss.str();
    for (const char* bad : {"malloc", "calloc", "realloc", "free(", "stdio", "printf", "//"})
      EXPECT_EQ(s.find(bad), std::string::npos) << f << " contains " << bad;
  }
}

}  // namespace
