// Start-up time of every tool against PCL's own pcl_convert_pcd_ascii_binary (Debian package pcl-tools): each runs
// `--help`, which parses the options and exits before touching a cloud, so what is measured is the process start:
// exec, loading and relocating the shared libraries, static initialisers, exit. In a batch over many small clouds
// this is most of a tool's time.
//
// The programs run interleaved, one round after the other, the order rotated every round, so that a load spike on
// the machine hits all of them alike; the table gives the median and the minimum of the rounds, and the ratio of
// each tool's median to PCL's tool's median from the same run.
//
// Usage: bench_startup [rounds=100] [tools-dir]     (prints a markdown table; ~1 s per 10 rounds)
//        tools-dir defaults to the build tree's tools/; pass an installed bin/ to measure an install.
// Without pcl_convert_pcd_ascii_binary on PATH (or in /usr/bin) the comparison is skipped, with a message.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

extern char** environ;

namespace {

// Every tool the build defines (tools/CMakeLists.txt), space-separated; a missing one fails the benchmark rather
// than leave a row out.
const char* const kToolNames = PCL_HAPTIC_TOOL_NAMES;
// The reference: a PCL tool that loads pcl_io (as every one of ours does) and exits at once on --help.
const char* const kPclTool = "pcl_convert_pcd_ascii_binary";
constexpr int kDefaultRounds = 100;

struct Program {
  std::string label;
  std::string path;
  bool must_succeed;       // ours exit 0 on --help; PCL's tool prints its syntax and exits 255
  std::vector<double> ms;  // one per round
};

bool isExecutable(const std::string& path) { return access(path.c_str(), X_OK) == 0; }

// PATH first, then /usr/bin (where Debian installs it), as a shell would find it.
std::string findOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  dirs += ":/usr/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, end - start);
    if (!dir.empty() && isExecutable(dir + "/" + name)) return dir + "/" + name;
    start = end + 1;
  }
  return {};
}

// Wall time of one `<path> --help`, stdout and stderr to /dev/null; exits the benchmark if the program crashes, or
// fails when it must succeed.
double runOnceMs(const Program& program) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  std::string help = "--help";
  char* argv[] = {const_cast<char*>(program.path.c_str()), help.data(), nullptr};

  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, program.path.c_str(), &actions, nullptr, argv, environ);
  int status = 0;
  if (spawned == 0) waitpid(pid, &status, 0);
  const auto stop = std::chrono::steady_clock::now();
  posix_spawn_file_actions_destroy(&actions);

  if (spawned != 0 || !WIFEXITED(status) || (program.must_succeed && WEXITSTATUS(status) != 0)) {
    std::fprintf(stderr, "bench_startup: '%s --help' failed (spawn %d, status %d)\n", program.path.c_str(), spawned,
                 status);
    std::exit(1);
  }
  return std::chrono::duration<double, std::milli>(stop - start).count();
}

std::vector<std::string> splitWords(const std::string& text) {
  std::vector<std::string> words;
  size_t start = 0;
  while ((start = text.find_first_not_of(' ', start)) != std::string::npos) {
    const size_t end = std::min(text.find(' ', start), text.size());
    words.push_back(text.substr(start, end - start));
    start = end;
  }
  return words;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : kDefaultRounds;
  const std::string tools_dir = argc > 2 ? argv[2] : PCL_HAPTIC_TOOLS_DIR;
  if (rounds < 1) {
    std::fprintf(stderr, "usage: bench_startup [rounds=%d] [tools-dir]\n", kDefaultRounds);
    return 2;
  }

  std::vector<Program> programs;
  const std::string pcl_tool = findOnPath(kPclTool);
  if (pcl_tool.empty()) {
    std::printf("%s not found (Debian package pcl-tools): no comparison with PCL's tool, our tools only\n\n",
                kPclTool);
  } else {
    programs.push_back({std::string(kPclTool) + " (PCL)", pcl_tool, false, {}});
  }
  const bool compare = !pcl_tool.empty();
  for (const std::string& tool : splitWords(kToolNames)) {
    const std::string path = tools_dir + "/" + tool;
    if (!isExecutable(path)) {
      std::fprintf(stderr, "bench_startup: no executable %s\n", path.c_str());
      return 1;
    }
    programs.push_back({tool, path, true, {}});
  }

  // One warm-up round fills the page cache; it is not counted.
  for (const Program& program : programs) runOnceMs(program);
  for (int round = 0; round < rounds; ++round) {
    for (size_t i = 0; i < programs.size(); ++i) {
      Program& program = programs[(i + round) % programs.size()];
      program.ms.push_back(runOnceMs(program));
    }
  }

  std::printf("Start-up: `<tool> --help`, %d interleaved rounds, wall time per process\n\n", rounds);
  std::printf("| program | median ms | min ms |%s\n", compare ? " median / PCL's |" : "");
  std::printf("|---|---:|---:|%s\n", compare ? "---:|" : "");
  const double reference = compare ? median(programs.front().ms) : 0.0;
  for (const Program& program : programs) {
    const double med = median(program.ms);
    const double min = *std::min_element(program.ms.begin(), program.ms.end());
    if (compare) {
      std::printf("| %s | %.1f | %.1f | %.2f |\n", program.label.c_str(), med, min, med / reference);
    } else {
      std::printf("| %s | %.1f | %.1f |\n", program.label.c_str(), med, min);
    }
  }
  return 0;
}
