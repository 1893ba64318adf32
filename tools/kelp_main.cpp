// kelp: the command-line program. `kelp run CASE.xml --out DIR [--set KEY=VALUE ...]` runs a
// case; `kelp check` validates one; `kelp format` prints the case-file format reference.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "casefile/parser.hpp"
#include "io/run_output.hpp"
#include "tools/run_driver.hpp"

namespace {

// Exit codes (documented in the README).
constexpr int kExitOk = 0;
constexpr int kExitUsage = 1;
constexpr int kExitCase = 2;
constexpr int kExitRunFailed = 3;
constexpr int kExitOutput = 4;

const char* kUsage =
    "usage:\n"
    "  kelp run CASE.xml --out DIR [--set KEY=VALUE ...] [--quiet]\n"
    "  kelp check CASE.xml [--set KEY=VALUE ...]\n"
    "  kelp format            print the case-file format reference (Markdown)\n"
    "  kelp --help | --version\n"
    "--set overrides any case value, e.g. --set stem.segments=40 --set solver.rtol=1e-9\n"
    "(keys: docs/FORMAT.md). Exit codes: 0 ok, 1 usage, 2 bad case, 3 run failed, 4 output.\n";

struct Args {
  std::string command, case_file, out_dir;
  std::vector<std::string> overrides;
  bool quiet = false;
};

bool parse_args(int argc, char** argv, Args& a, std::string& error) {
  if (argc < 2) {
    error = "no command given";
    return false;
  }
  a.command = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= argc) {
        error = std::string(flag) + " needs a value";
        return {};
      }
      return argv[++i];
    };
    if (arg == "--out") {
      a.out_dir = value("--out");
    } else if (arg == "--set") {
      a.overrides.push_back(value("--set"));
    } else if (arg.rfind("--set=", 0) == 0) {
      a.overrides.push_back(arg.substr(6));
    } else if (arg == "--quiet") {
      a.quiet = true;
    } else if (!arg.empty() && arg[0] == '-') {
      error = "unknown option '" + arg + "'";
    } else if (a.case_file.empty()) {
      a.case_file = arg;
    } else {
      error = "unexpected argument '" + arg + "'";
    }
    if (!error.empty())
      return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  std::string error;
  if (argc >= 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::cout << kUsage;
    return kExitOk;
  }
  if (argc >= 2 && std::string(argv[1]) == "--version") {
    std::cout << "kelp 0.1.0\n";
    return kExitOk;
  }
  if (!parse_args(argc, argv, args, error)) {
    std::cerr << "kelp: " << error << "\n" << kUsage;
    return kExitUsage;
  }
  if (args.command == "format") {
    std::cout << kelp::casefile::format_reference_markdown();
    return kExitOk;
  }
  if (args.command != "run" && args.command != "check") {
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
  if (args.command == "check") {
    std::cout << "kelp: " << args.case_file << " is valid: case '" << spec.name << "', "
              << spec.stems.size() << " stem(s)\n";
    return kExitOk;
  }
  if (args.out_dir.empty()) {
    std::cerr << "kelp: run needs --out DIR\n" << kUsage;
    return kExitUsage;
  }
  try {
    kelp::app::RunOptions options;
    options.output_dir = args.out_dir;
    options.progress = args.quiet ? nullptr : &std::cout;
    const kelp::app::RunSummary summary = kelp::app::run_case(spec, options);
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
  } catch (const std::exception& e) {
    std::cerr << "kelp: error: " << e.what() << "\n";
    return kExitRunFailed;
  }
  return kExitOk;
}
