// --version on the three executables, and the provenance every generated file carries:
// the stamp in its first line, the same facts in report.json, the FNV-1a 64 hash of the
// model sources (recomputed here from the files), and the copy of the sources.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <sys/wait.h>

#include "cli_util.hpp"

namespace fs = std::filesystem;

namespace {

using rtigen_cli_test::slurp;

// stdout of a command and its exit status.
std::pair<int, std::string> run(const std::string& cmd) {
  std::string out;
  FILE* f = popen((cmd + " 2>/dev/null").c_str(), "r");
  if (!f) return {-1, ""};
  char buf[512];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  int rc = pclose(f);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, out};
}

fs::path scratch(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("rtigen_version_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

// The reference FNV-1a 64 (written from the definition, independently of the generator).
std::uint64_t fnv(const std::string& s, std::uint64_t h = 14695981039346656037ull) {
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string hex(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

const std::string kModels = std::string(RTIGEN_SOURCE_DIR) + "/models/";

}  // namespace

TEST(Version, EveryExecutablePrintsItsVersionAndExits0) {
  const std::regex form(R"(^(rtigen|rtigen-sim|rtigen-qp) [0-9]+\.[0-9]+\.[0-9]+( \(git [0-9a-f]{12}\))?\n$)");
  std::string first;
  for (const char* exe : {RTIGEN_EXE, RTIGEN_SIM_EXE, RTIGEN_QP_EXE}) {
    auto [rc, out] = run(std::string(exe) + " --version");
    EXPECT_EQ(rc, 0) << exe;
    EXPECT_TRUE(std::regex_match(out, form)) << exe << ": '" << out << "'";
    // the same version after the program's name on all three
    std::string v = out.substr(out.find(' '));
    if (first.empty()) first = v;
    EXPECT_EQ(v, first) << exe;
  }
  EXPECT_NE(first.find(RTIGEN_PROJECT_VERSION), std::string::npos) << first;
}

TEST(Version, EveryGeneratedFileIsStampedAndTheReportTracesTheSource) {
  fs::path out = scratch("vehicle");
  ASSERT_EQ(run(std::string(RTIGEN_EXE) + " " + kModels + "vehicle_nmpc.rti -q -D m=1100 -o " +
                out.string()).first, 0);
  nlohmann::json r = nlohmann::json::parse(slurp(out / "report.json"));
  const nlohmann::json& p = r["rtigen"];
  const std::string version = run(std::string(RTIGEN_EXE) + " --version").second;
  EXPECT_NE(version.find(p["version"].get<std::string>()), std::string::npos);
  EXPECT_NE(p["options"].get<std::string>().find("-D m=1100"), std::string::npos) << p["options"];
  EXPECT_NE(p["options"].get<std::string>().find("--integrator gl1"), std::string::npos);

  // the hash: over each source (path relative to the model's folder, NUL, text, NUL)
  std::uint64_t h = 14695981039346656037ull;
  ASSERT_EQ(p["sources"].size(), 3u);  // vehicle_nmpc.rti, vehicle.rti, include/vehicle_body.rti
  EXPECT_EQ(p["sources"][0]["path"], "vehicle_nmpc.rti");
  for (const auto& s : p["sources"]) {
    const std::string path = s["path"], text = slurp(kModels + path);
    EXPECT_EQ(s["fnv1a64"], hex(fnv(text))) << path;
    EXPECT_EQ(slurp(out / "model" / path), text) << "the kit's copy of " << path;
    h = fnv(path + std::string(1, '\0') + text + std::string(1, '\0'), h);
  }
  EXPECT_EQ(p["sources_fnv1a64"], hex(h));
  EXPECT_EQ(hex(fnv("a")), "af63dc4c8601ec8c");  // the reference's own check value

  // every C file, header, CMake and Makefile of the folder starts with the stamp
  const std::string stamp = p["stamp"];
  EXPECT_NE(stamp.find(hex(h)), std::string::npos);
  int stamped = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string(), text = slurp(e.path());
    const std::string line = text.substr(0, text.find('\n'));
    if (e.path().extension() == ".c" || e.path().extension() == ".h") {
      EXPECT_EQ(line, "/* " + stamp + " */") << name;
      ++stamped;
    } else if (name == "CMakeLists.txt" || name == "Makefile") {
      EXPECT_EQ(line, "# " + stamp) << name;
      ++stamped;
    }
  }
  EXPECT_GE(stamped, 8);
}

TEST(Version, SameInputSameBytesAndAnEditChangesTheHash) {
  fs::path a = scratch("a"), b = scratch("b"), m = scratch("m.rti");
  std::string text = slurp(kModels + "pendulum.rti");
  std::ofstream(m, std::ios::binary) << text;
  const std::string gen = std::string(RTIGEN_EXE) + " -q " + m.string() + " -o ";
  ASSERT_EQ(run(gen + a.string()).first, 0);
  ASSERT_EQ(run(gen + b.string()).first, 0);
  for (const auto& e : fs::recursive_directory_iterator(a))
    if (e.is_regular_file())
      EXPECT_EQ(slurp(e.path()), slurp(b / e.path().lexically_relative(a))) << e.path();
  // a comment added to the model: same C below the stamp, another hash in the stamp
  std::ofstream(m, std::ios::binary) << text << "# edited\n";
  ASSERT_EQ(run(gen + b.string()).first, 0);
  const std::string ha = nlohmann::json::parse(slurp(a / "report.json"))["rtigen"]["sources_fnv1a64"];
  const std::string hb = nlohmann::json::parse(slurp(b / "report.json"))["rtigen"]["sources_fnv1a64"];
  EXPECT_NE(ha, hb);
  const std::string ca = slurp(a / "pendulum_model.c"), cb = slurp(b / "pendulum_model.c");
  EXPECT_EQ(ca.substr(ca.find('\n')), cb.substr(cb.find('\n')));
  EXPECT_NE(ca.substr(0, ca.find('\n')).find(ha), std::string::npos);
}

TEST(Version, WithoutTheCommitARerunLeavesEveryFileAsItWas) {
  fs::path out = scratch("nocommit");
  const std::string gen = std::string(RTIGEN_EXE) + " -q --stamp-without-commit " + kModels +
                          "pendulum.rti -o " + out.string();
  ASSERT_EQ(run(gen).first, 0);
  nlohmann::json r = nlohmann::json::parse(slurp(out / "report.json"));
  EXPECT_EQ(r["rtigen"]["git_commit"], "");
  const std::string stamp = r["rtigen"]["stamp"];
  EXPECT_EQ(stamp.find("(git "), std::string::npos) << stamp;
  EXPECT_EQ(stamp.rfind("Generated by rtigen " + r["rtigen"]["version"].get<std::string>() + " from ", 0), 0u);
  // unchanged files are not rewritten: their time stamps stay (builds recompile nothing)
  const fs::path c = out / "pendulum_swingup.c";
  const auto before = fs::last_write_time(c);
  fs::last_write_time(c, before - std::chrono::hours(1));
  const auto aged = fs::last_write_time(c);
  ASSERT_EQ(run(gen).first, 0);
  EXPECT_EQ(fs::last_write_time(c), aged);
  // a changed file is: the stamp with the commit differs when built from a checkout
  ASSERT_EQ(run(std::string(RTIGEN_EXE) + " -q " + kModels + "pendulum.rti -o " + out.string()).first, 0);
  const std::string with = nlohmann::json::parse(slurp(out / "report.json"))["rtigen"]["stamp"];
  EXPECT_EQ(fs::last_write_time(c) != aged, with != stamp);
}
