// vfreg-robot's memory over a long hold: its resident set sampled once a second from
// /proc/PID/status while `--scenario hold` runs (simulated devices, the loops at their rates), and
// the least-squares slope of the second half of the run in MB per hour — with nothing recorded,
// and with --record streaming every row to a file. The target is flat: under 1 MB/h.
// realtime=1 pre-faults and locks a 64 MB heap reserve, inside which growth would not show in
// the resident set: measure with realtime=0 (the default).
//
//   robot_hold_rss [seconds=600] [realtime=0]

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace {

double rss_mb(pid_t pid) {  // VmRSS, MB; -1 once the process is gone
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      double kb = 0.0;
      in >> kb;
      return kb / 1024.0;
    }
    std::getline(in, key);
  }
  return -1.0;
}

struct Run {
  double start_mb = 0.0, end_mb = 0.0, slope_mb_h = 0.0, record_mb = 0.0;
  int exit_code = -1;
};

Run hold(double seconds, bool realtime, const std::string& record) {
  std::vector<std::string> args = {VFREG_ROBOT, "--scenario", "hold", "--duration-s", std::to_string(seconds),
                                   "--log-level", "warn"};
  if (!realtime) args.push_back("--no-realtime");
  if (!record.empty()) args.insert(args.end(), {"--record", record});
  std::fflush(stdout);  // the child must not inherit unwritten output
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::freopen("/dev/null", "w", stdout);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  std::vector<std::pair<double, double>> samples;  // (s, MB)
  const auto t0 = std::chrono::steady_clock::now();
  while (true) {
    std::this_thread::sleep_for(std::chrono::seconds(1));
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double mb = rss_mb(pid);
    int status = 0;
    if (mb < 0.0 || ::waitpid(pid, &status, WNOHANG) == pid) {
      Run r;
      r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      if (samples.size() < 4) return r;
      // Least squares over the second half (past start-up: mlockall, the heap reserve, the fixture).
      const std::size_t from = samples.size() / 2;
      double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
      for (std::size_t i = from; i < samples.size(); ++i) {
        const auto [x, y] = samples[i];
        n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y;
      }
      r.slope_mb_h = (n * sxy - sx * sy) / (n * sxx - sx * sx) * 3600.0;
      r.start_mb = samples[from].second;
      r.end_mb = samples.back().second;
      if (!record.empty() && fs::exists(record)) r.record_mb = static_cast<double>(fs::file_size(record)) / 1e6;
      return r;
    }
    samples.emplace_back(t, mb);
  }
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 600.0;
  bool realtime = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("seconds=", 0) == 0) seconds = std::stod(a.substr(8));
    if (a.rfind("realtime=", 0) == 0) realtime = a.substr(9) == "1";
  }
  const fs::path rec = fs::temp_directory_path() / ("robot_hold_rss_" + std::to_string(::getpid()) + ".csv");
  std::printf("vfreg-robot --scenario hold for %.0f s (%s), RSS sampled every second\n", seconds,
              realtime ? "SCHED_FIFO, mlockall" : "--no-realtime");
  std::printf("%-22s %10s %10s %12s %12s %5s\n", "run", "MB (half)", "MB (end)", "slope MB/h", "record MB", "exit");
  for (const bool recording : {false, true}) {
    const Run r = hold(seconds, realtime, recording ? rec.string() : "");
    std::printf("%-22s %10.2f %10.2f %12.3f %12.1f %5d\n", recording ? "--record (streamed)" : "nothing recorded",
                r.start_mb, r.end_mb, r.slope_mb_h, r.record_mb, r.exit_code);
    std::fflush(stdout);
  }
  fs::remove(rec);
  return 0;
}
