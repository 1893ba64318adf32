// `kelp sweep`: a case over a product or zip of --set values, one child `kelp run` per
// combination, measured with wait4, recorded in DIR/sweep.csv as the runs finish, resumable
// (tools/sweep.hpp).
#include "tools/sweep.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "casefile/parser.hpp"
#include "tools/sweep_metrics.hpp"

namespace kelp::app {

namespace fs = std::filesystem;

namespace {

constexpr int kExitOk = 0, kExitUsage = 1, kExitCase = 2, kExitRunFailed = 3, kExitOutput = 4;

const char* kSweepUsage =
    "usage: kelp sweep CASE.xml --out DIR --vary KEY=V1,V2,... [--vary KEY=...] [--zip]\n"
    "                  [--set KEY=VALUE ...] [--threads N] [--repeat R]\n"
    "                  [--reference RUN_DIR_OR_CSV] [--metric NAME ...] [--periods K]\n"
    "                  [--gauge NAME] [--quiet]\n"
    "Runs every combination of the --vary lists (a product; --zip pairs them element by\n"
    "element), each as `kelp run` in DIR/<key=value,...>/ (log: run.log), and writes one row\n"
    "per run to DIR/sweep.csv as it finishes; a rerun skips the runs already in it.\n"
    "Metrics (--metric, default by the kind of case): tip, static_error, period, sway, force,\n"
    "waves, rmse[:COL] (against --reference, default the sweep's last run).\n";

// A file descriptor, closed on destruction.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0)
      ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

std::string number_text(double v) {
  if (std::isnan(v))
    return "nan";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string duration_text(double s) {
  std::ostringstream o;
  if (!(s >= 0) || !std::isfinite(s))
    return "?";
  const long t = std::lround(s);
  if (t >= 3600)
    o << t / 3600 << "h" << std::setw(2) << std::setfill('0') << (t % 3600) / 60 << "m";
  else if (t >= 60)
    o << t / 60 << "m" << std::setw(2) << std::setfill('0') << t % 60 << "s";
  else
    o << std::fixed << std::setprecision(1) << s << "s";
  return o.str();
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i)
    out += (i ? sep : "") + v[i];
  return out;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos)
    return "";
  const auto b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

std::string safe_name(const std::string& s) {
  std::string out = s;
  for (char& c : out) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' ||
                    c == '+' || c == '-' || c == '=' || c == ',' || c == '[' || c == ']';
    if (!ok)
      c = '_';
  }
  return out;
}

bool parse_int(const std::string& v, int lo, int hi, int& out) {
  char* end = nullptr;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || n < lo || n > hi)
    return false;
  out = static_cast<int>(n);
  return true;
}

// Returns "" or the usage error.
std::string parse_sweep_args(int argc, char** argv, SweepOptions& o) {
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    std::string error;
    auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= argc) {
        error = std::string(flag) + " needs a value";
        return {};
      }
      return argv[++i];
    };
    if (arg == "--out") {
      o.out_dir = value("--out");
    } else if (arg == "--vary") {
      const std::string v = value("--vary");
      const auto eq = v.find('=');
      if (error.empty() && (eq == std::string::npos || eq == 0 || eq + 1 == v.size())) {
        error = "--vary needs KEY=V1,V2,..., got '" + v + "'";
      } else if (error.empty()) {
        const std::string key = trim(v.substr(0, eq));
        std::vector<std::string> values = split_fields(v.substr(eq + 1), ',');
        for (std::size_t k = 0; k < values.size(); ++k) {
          values[k] = trim(values[k]);
          if (values[k].empty())
            error = "--vary " + key + ": an empty value in '" + v.substr(eq + 1) + "'";
          else if (std::find(values.begin(), values.begin() + k, values[k]) != values.begin() + k)
            error = "--vary " + key + ": the value '" + values[k] + "' is given twice";
        }
        for (const auto& [k, vals] : o.vary) {
          if (k == key)
            error = "--vary " + key + " is given twice";
        }
        o.vary.emplace_back(key, values);
      }
    } else if (arg == "--zip") {
      o.zip = true;
    } else if (arg == "--set") {
      o.overrides.push_back(value("--set"));
    } else if (arg == "--threads") {
      const std::string v = value("--threads");
      if (error.empty() && !parse_int(v, 1, 4096, o.threads))
        error = "--threads needs a whole number >= 1, got '" + v + "'";
    } else if (arg == "--repeat") {
      const std::string v = value("--repeat");
      if (error.empty() && !parse_int(v, 1, 1000, o.repeat))
        error = "--repeat needs a whole number from 1 to 1000, got '" + v + "'";
    } else if (arg == "--periods") {
      const std::string v = value("--periods");
      if (error.empty() && !parse_int(v, 1, 100000, o.periods))
        error = "--periods needs a whole number >= 1, got '" + v + "'";
    } else if (arg == "--gauge") {
      o.gauge = value("--gauge");
    } else if (arg == "--reference") {
      o.reference = value("--reference");
    } else if (arg == "--metric") {
      o.metrics.push_back(value("--metric"));
    } else if (arg == "--quiet") {
      o.quiet = true;
    } else if (!arg.empty() && arg[0] == '-') {
      error = "unknown option '" + arg + "'";
    } else if (o.case_file.empty()) {
      o.case_file = arg;
    } else {
      error = "unexpected argument '" + arg + "'";
    }
    if (!error.empty())
      return error;
  }
  if (o.case_file.empty())
    return "sweep needs a case file";
  if (o.out_dir.empty())
    return "sweep needs --out DIR";
  if (o.vary.empty())
    return "sweep needs at least one --vary KEY=V1,V2,...";
  for (const std::string& s : o.overrides) {
    const std::string key = trim(s.substr(0, s.find('=')));
    for (const auto& [k, vals] : o.vary) {
      if (k == key)
        return "--set " + s + ": " + key + " is also varied (--vary); give it in one place";
    }
  }
  return "";
}

// The child's measured figures.
struct ChildResult {
  int exit_code = 0;
  double wall = 0, cpu = 0, peak_mib = 0;
};

// Runs `exe args...` with stdout and stderr to `log_path` and waits for it (wait4: CPU time
// and peak resident memory of the child), calling `tick(elapsed seconds)` every `every` s while
// it runs. The child is killed when the sweep dies.
ChildResult run_child(const std::string& exe, const std::vector<std::string>& args,
                      const std::string& log_path, double every,
                      const std::function<void(double)>& tick) {
  Fd log(::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
  if (log.get() < 0)
    throw std::runtime_error(log_path + ": cannot open for writing: " + std::strerror(errno));
  std::vector<std::string> all = args;
  all.insert(all.begin(), exe);
  std::vector<char*> argv;
  for (std::string& a : all)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  std::cout.flush();
  const pid_t parent = ::getpid();
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0)
    throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {  // child: async-signal-safe calls only
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent)
      ::_exit(127);
    ::dup2(log.get(), STDOUT_FILENO);
    ::dup2(log.get(), STDERR_FILENO);
    ::execv(exe.c_str(), argv.data());
    const char msg[] = "kelp sweep: exec of the kelp binary failed\n";
    [[maybe_unused]] const ssize_t w = ::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(127);
  }
  int status = 0;
  struct rusage ru {};
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  double next_tick = every;
  while (true) {  // polled every 5 ms: the wall time is the child's to within that
    const pid_t got = ::wait4(pid, &status, WNOHANG, &ru);
    if (got == pid)
      break;
    if (got < 0 && errno != EINTR)
      throw std::runtime_error(std::string("wait4 failed: ") + std::strerror(errno));
    if (tick && elapsed() >= next_tick) {
      tick(elapsed());
      next_tick += every;
    }
    ::usleep(5000);
  }
  ChildResult r;
  r.wall = elapsed();
  r.cpu = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
          1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  r.peak_mib = static_cast<double>(ru.ru_maxrss) / 1024.0;  // KiB on Linux
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

// The ETA of the last progress line of a run's log ("" when there is none yet).
std::string run_eta(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const std::streamoff size = in.tellg();
  if (size <= 0)
    return "";
  const std::streamoff from = std::max<std::streamoff>(0, size - 4096);
  in.seekg(from);
  std::string tail(static_cast<std::size_t>(size - from), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  const auto at = tail.rfind("ETA ");
  if (at == std::string::npos)
    return "";
  const auto end = tail.find_first_of("\n\r", at);
  std::string eta =
      tail.substr(at + 4, end == std::string::npos ? std::string::npos : end - at - 4);
  const auto cut = eta.find("  ");  // the extra figures after the ETA
  return eta.substr(0, cut);
}

// IDA steps (stems) or SPH steps and particles (fluid) from a run's log.
void parse_log(const std::string& path, double& steps, double& particles) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  static const std::regex ida(R"(([0-9]+) IDA steps)"), sph(R"(s wall, ([0-9]+) steps \()"),
      parts(R"(SPH fluid [23]D, ([0-9]+) particles)");
  std::smatch m;
  double ida_steps = 0;
  bool any_ida = false;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), ida); it != std::sregex_iterator();
       ++it) {
    ida_steps += std::stod((*it)[1]);
    any_ida = true;
  }
  particles = std::regex_search(text, m, parts) ? std::stod(m[1]) : 0.0;
  if (std::regex_search(text, m, sph))
    steps = std::stod(m[1]);
  else
    steps = any_ida ? ida_steps : std::numeric_limits<double>::quiet_NaN();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Appends one line with a single write(2) on an O_APPEND descriptor and syncs it, so a sweep
// killed at any point leaves whole rows only (a torn last line is dropped on resume).
void append_line(const std::string& path, const std::string& line) {
  Fd fd(::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644));
  if (fd.get() < 0)
    throw std::runtime_error(path + ": cannot open for appending: " + std::strerror(errno));
  const std::string text = line + "\n";
  const ssize_t n = ::write(fd.get(), text.data(), text.size());
  if (n != static_cast<ssize_t>(text.size()) || ::fsync(fd.get()) != 0)
    throw std::runtime_error(path + ": write failed: " + std::strerror(errno));
}

// Replaces `path` atomically by `lines`.
void rewrite_file(const std::string& path, const std::vector<std::string>& lines) {
  const std::string tmp = path + ".tmp";
  {
    Fd fd(::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
    if (fd.get() < 0)
      throw std::runtime_error(tmp + ": cannot open for writing: " + std::strerror(errno));
    std::string text;
    for (const std::string& l : lines)
      text += l + "\n";
    if (::write(fd.get(), text.data(), text.size()) != static_cast<ssize_t>(text.size()) ||
        ::fsync(fd.get()) != 0)
      throw std::runtime_error(tmp + ": write failed: " + std::strerror(errno));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error(path + ": rename failed: " + std::strerror(errno));
}

// The complete lines of an existing sweep.csv; a torn last line (no newline) is cut off.
std::vector<std::string> read_sweep_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const auto last = text.rfind('\n');
  const std::size_t keep = last == std::string::npos ? 0 : last + 1;
  if (keep != text.size()) {
    fs::resize_file(path, keep);
    text.resize(keep);
  }
  std::vector<std::string> lines;
  std::stringstream ls(text);
  std::string line;
  while (std::getline(ls, line)) {
    if (!line.empty())
      lines.push_back(line);
  }
  return lines;
}

// The closing table: the run's values, its exit code and measured figures, and every metric.
void print_table(std::ostream& out, const std::vector<std::string>& header,
                 const std::vector<std::vector<std::string>>& rows, std::size_t values,
                 std::size_t first_metric) {
  std::vector<std::size_t> cols;
  for (std::size_t c = 0; c < values; ++c)
    cols.push_back(c);
  for (const char* name : {"exit_code", "wall_s", "cpu_s", "peak_rss_MiB", "steps"}) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it != header.end())
      cols.push_back(static_cast<std::size_t>(it - header.begin()));
  }
  for (std::size_t c = first_metric; c < header.size(); ++c)
    cols.push_back(c);
  auto cell = [&](const std::vector<std::string>& row, std::size_t c) -> std::string {
    if (c >= row.size())
      return "";
    if (c < values)
      return row[c];
    char* end = nullptr;
    const double v = std::strtod(row[c].c_str(), &end);
    if (row[c].empty() || *end != '\0')
      return row[c];
    std::ostringstream o;
    o << std::setprecision(4) << v;
    return o.str();
  };
  std::vector<std::size_t> width;
  for (std::size_t c : cols) {
    std::size_t w = header[c].size();
    for (const auto& r : rows)
      w = std::max(w, cell(r, c).size());
    width.push_back(w);
  }
  for (std::size_t k = 0; k < cols.size(); ++k)
    out << (k ? "  " : "") << std::left << std::setw(static_cast<int>(width[k])) << header[cols[k]];
  out << "\n";
  for (const auto& r : rows) {
    for (std::size_t k = 0; k < cols.size(); ++k)
      out << (k ? "  " : "") << std::left << std::setw(static_cast<int>(width[k]))
          << cell(r, cols[k]);
    out << "\n";
  }
}

std::string self_exe() {
  std::vector<char> buf(4096);
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0)
    throw std::runtime_error("cannot read /proc/self/exe");
  return std::string(buf.data(), static_cast<std::size_t>(n));
}

}  // namespace

std::vector<SweepRun> sweep_runs(const SweepOptions& o) {
  std::vector<SweepRun> runs;
  if (o.vary.empty())
    return runs;
  auto make = [&](const std::vector<std::size_t>& idx) {
    SweepRun r;
    std::vector<std::string> parts;
    for (std::size_t k = 0; k < o.vary.size(); ++k) {
      const std::string& v = o.vary[k].second[idx[k]];
      r.sets.push_back(o.vary[k].first + "=" + v);
      r.values.push_back(v);
      parts.push_back(o.vary[k].first + "=" + v);
    }
    r.name = safe_name(join(parts, ","));
    return r;
  };
  if (o.zip) {
    const std::size_t n = o.vary.front().second.size();
    for (const auto& [k, vals] : o.vary) {
      if (vals.size() != n)
        throw std::invalid_argument("--zip needs lists of one length: " + o.vary.front().first +
                                    " has " + std::to_string(n) + " values, " + k + " has " +
                                    std::to_string(vals.size()));
    }
    for (std::size_t i = 0; i < n; ++i)
      runs.push_back(make(std::vector<std::size_t>(o.vary.size(), i)));
    return runs;
  }
  std::vector<std::size_t> idx(o.vary.size(), 0);
  while (true) {
    runs.push_back(make(idx));
    std::size_t k = o.vary.size();
    while (k > 0) {
      --k;
      if (++idx[k] < o.vary[k].second.size())
        break;
      idx[k] = 0;
      if (k == 0)
        return runs;
    }
  }
}

int sweep_main(int argc, char** argv) {
  for (int i = 2; i < argc; ++i) {
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      std::cout << kSweepUsage;
      return kExitOk;
    }
  }
  SweepOptions o;
  if (const std::string error = parse_sweep_args(argc, argv, o); !error.empty()) {
    std::cerr << "kelp sweep: " << error << "\n" << kSweepUsage;
    return kExitUsage;
  }
  std::vector<SweepRun> runs;
  try {
    runs = sweep_runs(o);
  } catch (const std::invalid_argument& e) {
    std::cerr << "kelp sweep: " << e.what() << "\n";
    return kExitUsage;
  }
  // Every run's case is parsed with its values before anything runs.
  casefile::CaseSpec base;
  std::vector<casefile::CaseSpec> specs;
  try {
    base = casefile::parse_case_file(o.case_file, o.overrides);
  } catch (const casefile::CaseError& e) {
    std::cerr << "kelp sweep: error: " << e.what() << "\n";
    return kExitCase;
  }
  for (const SweepRun& r : runs) {
    std::vector<std::string> sets = o.overrides;
    sets.insert(sets.end(), r.sets.begin(), r.sets.end());
    try {
      specs.push_back(casefile::parse_case_file(o.case_file, sets));
    } catch (const casefile::CaseError& e) {
      std::cerr << "kelp sweep: error: run " << r.name << ": " << e.what() << "\n";
      return kExitCase;
    }
  }
  MetricPlan plan;
  std::vector<MetricPlan> plans;
  try {
    plan = plan_metrics(base, o.metrics, o.periods, o.gauge);
    std::vector<std::string> names = plan.extractors;
    for (std::string& n : names) {
      if (n == "rmse")
        n = "rmse:" + plan.rmse_column;
    }
    for (const casefile::CaseSpec& s : specs)
      plans.push_back(plan_metrics(s, names, o.periods, o.gauge));
  } catch (const std::invalid_argument& e) {
    std::cerr << "kelp sweep: " << e.what() << "\n";
    return kExitUsage;
  }
  ReferenceSeries given_ref;
  if (!o.reference.empty()) {
    try {
      given_ref = load_reference(plan, o.reference);
    } catch (const std::runtime_error& e) {
      std::cerr << "kelp sweep: --reference: " << e.what() << "\n";
      return kExitUsage;
    }
  }

  // Rows are identified by their values (a value never holds a comma).
  std::vector<std::string> header;
  for (const auto& [k, vals] : o.vary)
    header.push_back(k);
  for (const char* c : {"exit_code", "repeats", "wall_s", "wall_min_s", "cpu_s", "peak_rss_MiB",
                        "particles", "steps"})
    header.push_back(c);
  const std::size_t first_metric = header.size();
  for (const std::string& c : plan.columns())
    header.push_back(c);
  const std::string header_line = join(header, ",");

  const std::string csv = o.out_dir + "/sweep.csv";
  std::vector<std::vector<std::string>> done;  // the values of the rows already written
  std::string exe;
  try {
    fs::create_directories(o.out_dir);
    if (fs::exists(csv)) {
      const std::vector<std::string> lines = read_sweep_csv(csv);
      if (!lines.empty() && lines.front() != header_line) {
        std::cerr << "kelp sweep: " << csv
                  << " was written by a different sweep (its header differs:\n  " << lines.front()
                  << "\nwanted\n  " << header_line << "\n); use another --out or remove it\n";
        return kExitUsage;
      }
      if (lines.empty())
        rewrite_file(csv, {header_line});
      for (std::size_t i = 1; i < lines.size(); ++i) {
        std::vector<std::string> cells = split_fields(lines[i], ',');
        cells.resize(o.vary.size());
        done.push_back(cells);
      }
    } else {
      append_line(csv, header_line);
    }
    exe = self_exe();
  } catch (const std::exception& e) {
    std::cerr << "kelp sweep: output error: " << e.what() << "\n";
    return kExitOutput;
  }

  const std::size_t total = runs.size();
  std::size_t skipped = 0;
  for (const SweepRun& r : runs)
    skipped += std::count(done.begin(), done.end(), r.values) > 0 ? 1 : 0;
  std::ostream& log = std::cout;
  if (!o.quiet) {
    log << "kelp sweep: " << o.case_file << ", " << total << " run(s)"
        << (o.repeat > 1 ? " x " + std::to_string(o.repeat) + " repeats" : "") << " in "
        << o.out_dir
        << (skipped ? ", " + std::to_string(skipped) + " already in sweep.csv (skipped)" : "")
        << "\n";
  }
  double wall_this = 0;
  std::size_t ran = 0, finished = skipped;
  const ReferenceSeries* ref_now = o.reference.empty() ? nullptr : &given_ref;
  try {
    for (std::size_t i = 0; i < total; ++i) {
      const SweepRun& r = runs[i];
      if (std::count(done.begin(), done.end(), r.values) > 0)
        continue;
      const std::string dir = o.out_dir + "/" + r.name;
      fs::create_directories(dir);
      if (!o.quiet) {
        const double eta =
            ran ? wall_this / static_cast<double>(ran) * static_cast<double>(total - finished)
                : std::numeric_limits<double>::quiet_NaN();
        log << "sweep: " << finished << "/" << total << " done, running " << r.name << " (" << i + 1
            << " of " << total << "), ETA " << (ran ? duration_text(eta) : "after 1 run") << "\n"
            << std::flush;
      }
      std::vector<std::string> args = {"run", o.case_file, "--out", dir};
      for (const std::string& s : o.overrides)
        args.insert(args.end(), {"--set", s});
      for (const std::string& s : r.sets)
        args.insert(args.end(), {"--set", s});
      if (o.threads > 0)
        args.insert(args.end(), {"--threads", std::to_string(o.threads)});
      std::vector<double> walls, cpus;
      double peak = 0;
      int exit_code = 0;
      for (int rep = 0; rep < o.repeat; ++rep) {
        auto tick = [&](double elapsed) {
          const std::string eta = run_eta(dir + "/run.log");
          log << "sweep: " << finished << "/" << total << " done, " << r.name << " running for "
              << duration_text(elapsed) << (eta.empty() ? "" : " (its ETA " + eta + ")") << "\n"
              << std::flush;
        };
        const ChildResult c =
            run_child(exe, args, dir + "/run.log", 10.0,
                      o.quiet ? std::function<void(double)>() : std::function<void(double)>(tick));
        walls.push_back(c.wall);
        cpus.push_back(c.cpu);
        peak = std::max(peak, c.peak_mib);
        if (exit_code == 0)
          exit_code = c.exit_code;
        wall_this += c.wall;
      }
      ++ran;
      ++finished;
      double steps = 0, particles = 0;
      parse_log(dir + "/run.log", steps, particles);
      const std::vector<double> m = compute_metrics(plans[i], dir, ref_now);
      std::vector<std::string> row = r.values;
      for (double v :
           {static_cast<double>(exit_code), static_cast<double>(o.repeat), median(walls),
            *std::min_element(walls.begin(), walls.end()), median(cpus), peak, particles, steps})
        row.push_back(number_text(v));
      for (double v : m)
        row.push_back(number_text(v));
      append_line(csv, join(row, ","));
      if (!o.quiet) {
        log << std::setprecision(4) << "sweep: " << r.name << ": exit " << exit_code << ", wall "
            << median(walls) << " s, cpu " << median(cpus) << " s, " << peak << " MiB"
            << (exit_code ? " (see " + dir + "/run.log)" : "") << "\n";
      }
    }

    // The reference-relative metrics against the sweep's last run, now that it exists.
    std::vector<std::string> lines = read_sweep_csv(csv);
    std::vector<std::vector<std::string>> rows;
    for (std::size_t i = 1; i < lines.size(); ++i)
      rows.push_back(split_fields(lines[i], ','));
    const std::size_t exit_col = o.vary.size();
    auto run_of = [&](const std::vector<std::string>& row) {
      return std::find_if(runs.begin(), runs.end(), [&](const SweepRun& x) {
        return row.size() >= x.values.size() &&
               std::equal(x.values.begin(), x.values.end(), row.begin());
      });
    };
    if (plan.uses_reference() && o.reference.empty()) {
      const std::string ref_dir = o.out_dir + "/" + runs.back().name;
      const auto last = std::find_if(
          rows.begin(), rows.end(), [&](const auto& row) { return run_of(row) == runs.end() - 1; });
      ReferenceSeries ref;
      bool have_ref = last != rows.end() && (*last)[exit_col] == "0";
      if (have_ref) {
        try {
          ref = load_reference(plan, ref_dir);
        } catch (const std::runtime_error& e) {
          have_ref = false;
          std::cerr << "kelp sweep: warning: no rmse/mae: the last run is no reference: "
                    << e.what() << "\n";
        }
      }
      if (have_ref) {
        for (auto& row : rows) {
          const auto it = run_of(row);
          if (it == runs.end() || row.size() != header.size())
            continue;
          const std::vector<double> m = compute_metrics(
              plans[static_cast<std::size_t>(it - runs.begin())], o.out_dir + "/" + it->name, &ref);
          for (std::size_t k = 0; k < m.size(); ++k)
            row[first_metric + k] = number_text(m[k]);
        }
        std::vector<std::string> out = {header_line};
        for (const auto& row : rows)
          out.push_back(join(row, ","));
        rewrite_file(csv, out);
        if (!o.quiet)
          log << "sweep: rmse/mae against the last run, " << runs.back().name << "\n";
      }
    }
    bool all_ok = true;
    for (const auto& row : rows)
      all_ok = all_ok && row.size() > exit_col && row[exit_col] == "0";
    if (!o.quiet) {
      log << "sweep: " << rows.size() << "/" << total << " runs in " << csv << "\n";
      print_table(log, header, rows, o.vary.size(), first_metric);
    }
    return all_ok ? kExitOk : kExitRunFailed;
  } catch (const std::exception& e) {
    std::cerr << "kelp sweep: output error: " << e.what() << "\n";
    return kExitOutput;
  }
}

}  // namespace kelp::app
