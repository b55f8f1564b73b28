#pragma once
// rtigen-sim as a batch job: its output folder appears only when complete, a signal stops
// it cleanly, progress goes to stderr, and the figures can be drawn at the end.
#include <filesystem>
#include <functional>
#include <string>

namespace rtigen::sim {

// A run's folder DIR, written as the hidden sibling .DIR.partial-PID and renamed to DIR
// when complete (an earlier DIR is replaced), so that a killed run leaves no DIR that
// looks finished; destroyed without commit(), it removes what it wrote.
class RunFolder {
 public:
  explicit RunFolder(const std::filesystem::path& dir);  // throws std::runtime_error
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;
  const std::filesystem::path& path() const { return tmp_; }  // where to write
  const std::filesystem::path& final_path() const { return dir_; }
  void commit();  // throws std::runtime_error

 private:
  std::filesystem::path dir_, tmp_;
  bool committed_ = false;
};

// SIGINT / SIGTERM / SIGHUP set a flag that stop_signal() returns (0: none), instead of
// ending the process, so the run stops after its sample and removes its folder.
void catch_stop_signals();
int stop_signal();

// The progress callback for RunOptions::progress: a line on stderr every `every` samples
// (every > 0), or one line kept up to date on a terminal (every == 0, tty); nothing
// otherwise. It returns false once a stop signal has arrived.
std::function<bool(long, long, double)> progress_reporter(long every, bool tty,
                                                          const std::string& name);

// Runs the plotting script (scripts/plot_scenario.py, copied beside the executable) on a
// run folder; returns its exit status (127: not found), after printing why on stderr.
int plot_run(const std::filesystem::path& dir);

}  // namespace rtigen::sim
