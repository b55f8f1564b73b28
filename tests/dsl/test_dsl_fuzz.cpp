// Mutated versions of a real model: whatever the damage, the front end either accepts
// the text or throws dsl::Error with a position inside the file. Any other exception,
// a crash or a hang fails the test. (Deterministic: fixed seed.)
#include <random>

#ifndef FUZZ_N
#define FUZZ_N 3000
#endif

#include "dsl_test_util.hpp"

namespace rtigen::dsl::test {
namespace {

const char* kSeed = R"(model pendulum
  const M = 1.0, m = 0.1, l = 0.8, g = 9.81, n = 3
  state   p, theta, v, omega, z[n]
  control F
  param mu
  let s = sin(theta), c = cos(theta), den = M + m - m*c^2
  def f(a, b) = smax(a, b, 0.1) + sabs(a - b, 1e-3)
  der p     = v
  der theta = omega
  der v     = (-m*l*s*omega^2 + m*g*c*s + F) / den
  der omega = (-m*l*c*s*omega^2 + F*c + (M + m)*g*s) / (l*den)
  for i in 0..n-1
    let q[i] = f(z[i], mu) * atan2(z[n-1-i], 2)
    der z[i] = -q[i] + sum([1, 2, 3])
  end
  independent sdist rate 1 + v^2
  output pos = [p, theta, sum(q)]
end
)";

TEST(DslFuzz, MutationsGiveErrorsNotCrashes) {
  std::mt19937 rng(12345);
  const std::string seed = kSeed;
  const std::string alphabet = "()[],=+-*/^.#\\\"\n x0123456789e_abcdefghijklmnopqrstuvwxyz\t\xc3\xff";
  ASSERT_NO_THROW(parse_string(seed, "f.rti"));
  int accepted = 0, rejected = 0;
  for (int iter = 0; iter < FUZZ_N; ++iter) {
    std::string s = seed;
    int edits = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < edits; ++k) {
      std::size_t pos = rng() % (s.size() + 1);
      switch (rng() % 4) {
        case 0: if (pos < s.size()) s.erase(pos, 1 + rng() % 6); break;
        case 1: s.insert(pos, 1, alphabet[rng() % alphabet.size()]); break;
        case 2: if (pos < s.size()) s[pos] = alphabet[rng() % alphabet.size()]; break;
        case 3: {  // duplicate a chunk (repeated statements, unbalanced brackets)
          std::size_t a = rng() % s.size(), len = rng() % 40;
          s.insert(pos, s.substr(a, len));
          break;
        }
      }
    }
    try {
      parse_string(s, "f.rti");
      ++accepted;
    } catch (const Error& e) {
      ++rejected;
      ASSERT_FALSE(format_diagnostic(e).empty());
      if (e.loc.file == "f.rti") {
        ASSERT_GE(e.loc.line, 1) << s;
        ASSERT_GE(e.loc.col, 1) << s;
      }
    } catch (const std::exception& e) {
      FAIL() << "non-DSL exception '" << e.what() << "' for:\n" << s;
    }
  }
  EXPECT_GT(rejected, 1000);
  EXPECT_GT(accepted, 10);  // the seed itself and harmless edits (comments, digits)
}

}  // namespace
}  // namespace rtigen::dsl::test
