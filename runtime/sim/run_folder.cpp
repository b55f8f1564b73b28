#include "run_folder.hpp"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fcntl.h>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace rtigen::sim {

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop(int sig) { g_stop = sig; }

fs::path normal_dir(const fs::path& dir) {
  fs::path d = dir.lexically_normal();
  if (d.filename().empty()) d = d.parent_path();  // "runs/7/"
  if (d.empty() || d.filename() == "." || d.filename() == "..")
    throw std::runtime_error(dir.string() + ": not a folder name an output can be renamed to");
  return d;
}

fs::path sibling(const fs::path& dir, const char* what) {
  return dir.parent_path() / ("." + dir.filename().string() + "." + what + "-" + std::to_string(getpid()));
}

}  // namespace

RunFolder::RunFolder(const fs::path& dir) : dir_(normal_dir(dir)), tmp_(sibling(dir_, "partial")) {
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec))
    throw std::runtime_error(dir_.string() + ": exists and is not a folder");
  if (!dir_.parent_path().empty()) fs::create_directories(dir_.parent_path());
  fs::remove_all(tmp_, ec);
  fs::create_directory(tmp_);
}

RunFolder::~RunFolder() {
  std::error_code ec;
  if (!committed_) fs::remove_all(tmp_, ec);
}

void RunFolder::commit() {
  std::error_code ec;
  fs::path old;
  if (fs::exists(dir_, ec)) {  // an earlier run's: moved aside, then removed
    old = sibling(dir_, "old");
    fs::remove_all(old, ec);
    fs::rename(dir_, old);
  }
  fs::rename(tmp_, dir_);
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

void catch_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaction(s, &sa, nullptr);
}

int stop_signal() { return g_stop; }

std::function<bool(long, long, double)> progress_reporter(long every, bool tty,
                                                          const std::string& name) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  auto last = std::make_shared<Clock::time_point>(start - std::chrono::seconds(1));
  return [=](long done, long total, double where) {
    const Clock::time_point now = Clock::now();
    const bool line = every > 0 && (done % every == 0 || done == total);
    const bool redraw = every == 0 && tty && (now - *last > std::chrono::milliseconds(200) || done == total);
    if (line || redraw) {
      *last = now;
      const double s = std::chrono::duration<double>(now - start).count();
      std::fprintf(stderr, "%srtigen-sim: %s sample %ld/%ld (%.0f%%) at %.1f, %.1f s%s",
                   redraw ? "\r" : "", name.c_str(), done, total, 100.0 * done / total, where, s,
                   line || done == total ? "\n" : "");
      std::fflush(stderr);
    }
    return stop_signal() == 0;
  };
}

int plot_run(const fs::path& dir) {
  std::error_code ec;
  fs::path script = fs::read_symlink("/proc/self/exe", ec).parent_path() / "plot_scenario.py";
  if (!fs::exists(script, ec)) {
    std::cerr << "rtigen-sim: error: --plot: " << script.string() << " not found\n";
    return 127;
  }
  std::fflush(stdout);
  pid_t pid = fork();
  if (pid == 0) {  // its "plots: ..." line names the temporary folder: not shown
    int null = open("/dev/null", O_WRONLY);
    if (null >= 0) dup2(null, STDOUT_FILENO);
    execl(script.c_str(), script.c_str(), dir.c_str(), static_cast<char*>(nullptr));
    std::perror("rtigen-sim: --plot");
    _exit(127);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) < 0) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace rtigen::sim
