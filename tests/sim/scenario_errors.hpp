#pragma once
// The loader tests' check: the message of the ScenarioError that loading and checking a
// scenario text throws (against the test registry), and EXPECT_ERROR(text, parts...):
// every part is in it. Includers define error_of(text) with their file name.
#include <gtest/gtest.h>

#include <string>

#include "fake_solvers.hpp"
#include "scenario.hpp"
#include "scenario_check.hpp"

namespace simtest {

inline std::string scenario_error_of(const std::string& text, const std::string& file) {
  try {
    rtigen::sim::Scenario sc = rtigen::sim::parse_scenario(text, file);
    rtigen::sim::check_scenario(sc, test_registry());
  } catch (const rtigen::sim::ScenarioError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("WRONG EXCEPTION: ") + e.what();
  }
  return "no error";
}

}  // namespace simtest

#define EXPECT_ERROR(text, ...)                                                          \
  do {                                                                                   \
    std::string msg = error_of(text);                                                    \
    for (const char* part : {__VA_ARGS__})                                               \
      EXPECT_NE(msg.find(part), std::string::npos) << "expected '" << part << "' in: " << msg; \
  } while (0)
