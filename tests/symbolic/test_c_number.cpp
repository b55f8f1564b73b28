#include <gtest/gtest.h>

#include <cstdlib>

#include "emit/c_number.hpp"

using rtigen::emit::c_number;

TEST(CNumber, ShortestExactLiterals) {
  EXPECT_EQ(c_number(0.1), "0.1");
  EXPECT_EQ(c_number(2.0), "2.0");
  EXPECT_EQ(c_number(-3.5), "(-3.5)");
  EXPECT_EQ(c_number(1e-5), "1e-05");
  for (double v : {1.0 / 3.0, 9.81, 1093.3, 6.02214076e23, 5e-324, 1.7976931348623157e308}) {
    std::string s = c_number(v);
    if (s[0] == '(') s = s.substr(1, s.size() - 2);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
  }
}
