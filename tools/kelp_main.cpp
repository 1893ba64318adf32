// kelp: the command-line program. `kelp run CASE.xml --out DIR [--set KEY=VALUE ...]` runs a
// case (stems or an SPH fluid scene); `kelp check` validates one; `kelp info` prints a fluid
// scene's figures before running it; `kelp waves` compares a flume run's gauges with the target
// wave; `kelp sweep` runs a case over lists of --set values (tools/sweep.hpp); `kelp sample`
// samples a fluid run's field; `kelp format` prints the case-file format reference.
#include <exception>
#include <iostream>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "app/checkpoint.hpp"
#include "app/field_sample.hpp"
#include "app/fluid_run.hpp"
#include "app/stem_run.hpp"
#include "casefile/parser.hpp"
#include "common/command_line.hpp"
#include "io/run_output.hpp"
#include "tools/sweep.hpp"
#include "tools/wave_report.hpp"

namespace {

using namespace kelp::cli;  // exit codes, ArgReader, UsageError

constexpr int kMaxThreads = 4096;       // --threads
constexpr int kMaxReportWaves = 10000;  // --waves

const char* kUsage =
    "usage:\n"
    "  kelp run CASE.xml --out DIR [--set KEY=VALUE ...] [--quiet] [--threads N] [--resume]\n"
    "                         --resume: continue from DIR/checkpoint.h5 (docs/OUTPUT.md)\n"
    "  kelp check CASE.xml [--set KEY=VALUE ...]\n"
    "  kelp info CASE.xml [--set KEY=VALUE ...]   fluid scene: particles, h, c0, dt, memory;\n"
    "                         canopies: stems generated, arrangement, density\n"
    "  kelp waves CASE.xml RUN_DIR [--set KEY=VALUE ...] [--waves N] [--pair GAUGE,GAUGE]\n"
    "                         a flume or wave-window run's gauges against the target wave\n"
    "  kelp sweep CASE.xml --out DIR --vary KEY=V1,V2,... [--vary ...] [--zip] [--set ...]\n"
    "             [--threads N] [--repeat R] [--reference RUN_DIR_OR_CSV] [--metric NAME ...]\n"
    "                         every combination as a run, measured, in DIR/sweep.csv\n"
    "  kelp sample RUN_DIR (--points FILE | --line A B N | --plane A B C NU NV) ...\n"
    "                         sample a fluid run's field (kelp sample --help)\n"
    "  kelp format            print the case-file format reference (Markdown)\n"
    "  kelp --help | --version\n"
    "--set overrides any case value, e.g. --set stem.segments=40 --set fluid.dp=0.005\n"
    "--threads N: OpenMP threads of the fluid (default: OMP_NUM_THREADS)\n"
    "(keys: docs/FORMAT.md). Exit codes: 0 ok, 1 usage, 2 bad case (or a checkpoint of another\n"
    "case), 3 run failed, 4 output (or an unreadable checkpoint),\n"
    "128 + N stopped by signal N (130 SIGINT, 143 SIGTERM; output complete up to then).\n";

struct Args {
  std::string command, case_file, out_dir, run_dir;
  std::vector<std::string> overrides;
  kelp::app::WaveReportOptions waves;
  bool waves_given = false;  // --waves on the command line
  bool quiet = false;
  bool resume = false;  // run --resume
  int threads = 0;      // 0: OMP_NUM_THREADS decides
};

// `word` quoted for a POSIX shell when it needs it.
std::string shell_word(const std::string& word) {
  const bool plain = !word.empty() && word.find_first_not_of(
                                          "abcdefghijklmnopqrstuvwxyz"
                                          "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                          "0123456789_-+=./,:@%") == std::string::npos;
  if (plain)
    return word;
  std::string out = "'";
  for (const char c : word)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The command that continues an interrupted run from its checkpoint.
std::string resume_command(const char* program, const Args& a) {
  std::string cmd =
      shell_word(program) + " run " + shell_word(a.case_file) + " --out " + shell_word(a.out_dir);
  for (const std::string& set : a.overrides)
    cmd += " --set " + shell_word(set);
  if (a.threads > 0)
    cmd += " --threads " + std::to_string(a.threads);
  if (a.quiet)
    cmd += " --quiet";
  return cmd + " --resume";
}

// The words after the command; throws kelp::cli::UsageError.
Args parse_args(int argc, char** argv) {
  if (argc < 2)
    throw UsageError("no command given");
  Args a;
  a.command = argv[1];
  ArgReader words(argc, argv, 2);
  while (!words.done()) {
    const std::string arg = words.next();
    if (arg == "--out") {
      a.out_dir = words.value(arg, "a directory");
    } else if (arg == "--set") {
      a.overrides.push_back(words.value(arg, "KEY=VALUE"));
    } else if (arg.rfind("--set=", 0) == 0) {
      a.overrides.push_back(arg.substr(6));
    } else if (arg == "--threads") {
      a.threads = words.whole_number(arg, 1, kMaxThreads);
    } else if (arg == "--waves") {
      a.waves.waves = words.whole_number(arg, 1, kMaxReportWaves);
      a.waves_given = true;
    } else if (arg == "--pair") {
      const std::string v = words.value(arg, "two gauge names GAUGE,GAUGE");
      const auto comma = v.find(',');
      if (comma == std::string::npos || comma == 0 || comma + 1 == v.size())
        throw UsageError("--pair needs two gauge names separated by a comma, got '" + v + "'");
      a.waves.pair = std::make_pair(v.substr(0, comma), v.substr(comma + 1));
    } else if (arg == "--quiet") {
      a.quiet = true;
    } else if (arg == "--resume" && a.command == "run") {
      a.resume = true;
    } else if (!arg.empty() && arg[0] == '-') {
      throw UsageError("unknown option '" + arg + "'");
    } else if (a.case_file.empty()) {
      a.case_file = arg;
    } else if (a.command == "waves" && a.run_dir.empty()) {
      a.run_dir = arg;
    } else {
      throw UsageError("unexpected argument '" + arg + "'");
    }
  }
  return a;
}

// `kelp check`: the case parsed and checked, nothing built.
int check_command(const Args& args, const kelp::casefile::CaseSpec& spec) {
  std::cout << "kelp: " << args.case_file << " is valid: case '" << spec.name << "', ";
  if (spec.fluid)
    std::cout << spec.fluid->dimension << "D SPH fluid scene"
              << (spec.stems.empty()
                      ? ""
                      : " with " + std::to_string(spec.stems.size()) + " coupled stem(s)")
              << "\n";
  else
    std::cout << spec.stems.size() << " stem(s)\n";
  return kExitOk;
}

// `kelp waves`: a flume or window run's gauges against the target wave.
int waves_command(const Args& args, const kelp::casefile::CaseSpec& spec) {
  if (args.run_dir.empty()) {
    std::cerr << "kelp: waves needs the run's output directory after the case file\n" << kUsage;
    return kExitUsage;
  }
  try {
    if (spec.fluid && spec.fluid->wave_window) {
      kelp::app::WindowReportOptions o;
      if (args.waves_given)
        o.waves = args.waves.waves;
      kelp::app::print_window_report(kelp::app::analyse_window_run(spec, args.run_dir, o),
                                     std::cout);
    } else {
      kelp::app::print_wave_report(kelp::app::analyse_wave_run(spec, args.run_dir, args.waves),
                                   std::cout);
    }
  } catch (const kelp::casefile::CaseError& e) {
    std::cerr << "kelp: error: " << e.what() << "\n";
    return kExitCase;
  } catch (const std::invalid_argument& e) {
    std::cerr << "kelp: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "kelp: error: " << e.what() << "\n";
    return kExitOutput;
  }
  return kExitOk;
}

// `kelp info`: a fluid scene's figures and the canopies', nothing run.
int info_command(const Args& args, const kelp::casefile::CaseSpec& spec) {
  if (!spec.fluid) {
    std::cout << "kelp info: case '" << spec.name << "' (" << args.case_file
              << "): " << spec.stems.size() << " stem(s), no fluid scene\n";
    kelp::app::print_canopy_info(spec, std::cout);
    return kExitOk;
  }
  try {
    kelp::app::print_fluid_info(spec, std::cout);
  } catch (const kelp::casefile::CaseError& e) {
    std::cerr << "kelp: error: " << e.what() << "\n";
    return kExitCase;
  }
  return kExitOk;
}

// `kelp run` (and `--resume`): the case run to its end, failure or stop.
int run_case_command(const char* program, const Args& args, const kelp::casefile::CaseSpec& spec) {
  if (args.out_dir.empty()) {
    std::cerr << "kelp: run needs --out DIR\n" << kUsage;
    return kExitUsage;
  }
  try {
    kelp::app::RunOptions options;
    options.output_dir = args.out_dir;
    options.progress = args.quiet ? nullptr : &std::cout;
    if (args.threads > 0)
      kelp::app::set_threads(args.threads);
    std::unique_ptr<kelp::StateReader> checkpoint;
    if (args.resume) {
      checkpoint = kelp::app::open_checkpoint(args.out_dir, spec);
      options.resume = checkpoint.get();
    }
    kelp::app::install_stop_handlers();
    const kelp::app::RunSummary summary =
        spec.fluid ? kelp::app::run_fluid_case(spec, options) : kelp::app::run_case(spec, options);
    if (summary.status == kelp::app::RunStatus::Interrupted) {
      std::cerr << "kelp: " << summary.diagnosis << " at t = " << summary.end_time
                << " s; the output up to then is complete (status \"interrupted\")\n";
      if (summary.stop_checkpoint) {
        std::cerr << "kelp: checkpoint " << args.out_dir << "/checkpoint.h5 written; to resume:\n  "
                  << resume_command(program, args) << "\n";
      } else {
        std::cerr << "kelp: no checkpoint at the stop: " << summary.checkpoint_error << "\n";
      }
      return kExitSignalBase + summary.signal;
    }
    if (summary.status != kelp::app::RunStatus::Completed) {
      if (args.quiet)
        std::cerr << "kelp: run failed: " << summary.diagnosis << "\n";
      return kExitRunFailed;
    }
  } catch (const kelp::casefile::CaseError& e) {
    std::cerr << "kelp: error: " << e.what() << "\n";  // e.g. an unreadable velocity record
    return kExitCase;
  } catch (const kelp::io::OutputError& e) {
    std::cerr << "kelp: output error: " << e.what() << "\n";
    return kExitOutput;
  } catch (const kelp::StateError& e) {
    std::cerr << "kelp: cannot resume: " << e.what() << "\n";
    return kExitOutput;
  } catch (const std::bad_alloc&) {
    throw;  // main's message
  } catch (const std::exception& e) {
    std::cerr << "kelp: error: " << e.what() << "\n";
    return kExitRunFailed;
  }
  return kExitOk;
}

int run_command(int argc, char** argv) {
  if (argc >= 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::cout << kUsage;
    return kExitOk;
  }
  if (argc >= 2 && std::string(argv[1]) == "--version") {
    std::cout << "kelp 0.1.0\n";
    return kExitOk;
  }
  if (argc >= 2 && std::string(argv[1]) == "sweep")
    return kelp::app::sweep_main(argc, argv);
  if (argc >= 2 && std::string(argv[1]) == "sample") {
    const std::vector<std::string> rest(argv + 2, argv + argc);
    if (rest.size() == 1 && (rest[0] == "--help" || rest[0] == "-h")) {
      std::cout << kelp::app::kSampleUsage;
      return kExitOk;
    }
    return kelp::app::sample_command(rest, std::cout, std::cerr);
  }
  Args args;
  try {
    args = parse_args(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "kelp: " << e.what() << "\n" << kUsage;
    return kExitUsage;
  }
  if (args.command == "format") {
    std::cout << kelp::casefile::format_reference_markdown();
    return kExitOk;
  }
  if (args.command != "run" && args.command != "check" && args.command != "info" &&
      args.command != "waves") {
    std::cerr << "kelp: unknown command '" << args.command << "'\n" << kUsage;
    return kExitUsage;
  }
  if (args.case_file.empty()) {
    std::cerr << "kelp: " << args.command << " needs a case file\n" << kUsage;
    return kExitUsage;
  }
  kelp::casefile::CaseSpec spec;
  try {
    spec = kelp::casefile::parse_case_file(args.case_file, args.overrides);
  } catch (const kelp::casefile::CaseError& e) {
    std::cerr << "kelp: error: " << e.what() << "\n";
    return kExitCase;
  }
  if (args.command == "check")
    return check_command(args, spec);
  if (args.command == "waves")
    return waves_command(args, spec);
  if (args.command == "info")
    return info_command(args, spec);
  return run_case_command(argv[0], args, spec);
}

}  // namespace

// Every exception reaches a message and an exit code: case errors (2), output errors (4),
// running out of memory and any other failure (3).
int main(int argc, char** argv) {
  try {
    return run_command(argc, argv);
  } catch (const kelp::casefile::CaseError& e) {
    std::cerr << "kelp: error: " << e.what() << "\n";
    return kExitCase;
  } catch (const kelp::io::OutputError& e) {
    std::cerr << "kelp: output error: " << e.what() << "\n";
    return kExitOutput;
  } catch (const std::bad_alloc&) {
    std::cerr << "kelp: error: out of memory (the case needs more memory than this machine "
                 "gives; kelp info shows a fluid scene's estimate)\n";
    return kExitRunFailed;
  } catch (const std::exception& e) {
    std::cerr << "kelp: internal error: " << e.what() << "\n";
    return kExitRunFailed;
  } catch (...) {
    std::cerr << "kelp: internal error: an unknown exception\n";
    return kExitRunFailed;
  }
}
