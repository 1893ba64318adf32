// Stems without a fluid, as a RunScene (app/stem_run.hpp).
#include "app/stem_run.hpp"

#include <algorithm>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "app/stem_chain.hpp"
#include "io/run_output.hpp"

namespace kelp::app {

namespace {

// Checkpoint entries of the scene.
constexpr const char* kTimeState = "stems_time";
constexpr const char* kOutputState = "output/stems";
constexpr const char* kCanopyOutputState = "output/canopies";
std::string stem_state(const std::string& name) {
  return "stems/" + name;
}

class StemScene : public RunScene {
 public:
  StemScene(const casefile::CaseSpec& spec, const RunOptions& options)
      : spec_(spec), options_(options) {
    const std::shared_ptr<const hydro::FlowField> flow =
        spec.hydrodynamics ? make_flow(spec) : nullptr;
    std::vector<io::StemOutputInfo> infos;
    for (const casefile::StemCaseSpec& stem : spec.stems) {
      stems_.push_back(build_stem_chain(spec, stem, flow));
      infos.push_back(stem_output_info(stem));
    }
    if (const StateReader* resume = options.resume) {
      // Each chain restarts from its state at the checkpoint (a new BDF run: the continuation
      // agrees with the uninterrupted run within the integrator's tolerances).
      t_ = resume->real(kTimeState);
      for (StemChain& s : stems_) {
        s.chain->restore_state(*resume, stem_state(s.name));
        s.chain->restart();
      }
      output_ = std::make_unique<io::RunOutput>(options.output_dir, spec.name, infos,
                                                resume_point(*resume, kOutputState));
    } else {
      output_ = std::make_unique<io::RunOutput>(options.output_dir, spec.name, infos);
    }
    canopy_output_ =
        open_canopy_output(spec, options.output_dir, options.resume, kCanopyOutputState);
  }

  void save_state(StateWriter& w) override {
    w.real(kTimeState, t_);
    for (const StemChain& s : stems_)
      s.chain->save_state(w, stem_state(s.name));
    save_resume_point(w, kOutputState, output_->resume_point());
    if (canopy_output_)
      save_resume_point(w, kCanopyOutputState, canopy_output_->resume_point());
  }

  bool is_static() const { return spec_.run.mode == casefile::RunSpec::Mode::Static; }

  double time() const override { return t_; }

  void advance_to(double t, Progress& /*progress*/) override {
    try {
      for (StemChain& s : stems_)
        s.chain->advance_to(t);
    } catch (const mb::IntegrationError& e) {
      throw RunFailure(e.what());
    } catch (const std::invalid_argument& e) {
      throw RunFailure(e.what());
    }
    t_ = t;
    for (const StemChain& s : stems_) {
      const std::string bad = non_finite_state(s, t_);
      if (!bad.empty())
        throw RunFailure(bad);
    }
  }

  void write_frame() override {
    std::vector<io::StemFrame> frames;
    for (const StemChain& s : stems_)
      frames.push_back(stem_frame(*s.chain));
    output_->write_frame(t_, frames);
    if (canopy_output_)
      canopy_output_->write_frame(t_, frames);
  }

  // The largest motion measure of the stems (static relaxation).
  double motion() const {
    double worst = 0.0;
    for (const StemChain& s : stems_)
      worst = std::max(worst, s.chain->motion_measure());
    return worst;
  }

  std::string progress_detail() const override {
    if (!is_static())
      return {};
    std::ostringstream o;
    o << std::scientific << std::setprecision(2) << "   motion " << motion() << " (converged below "
      << spec_.run.static_tolerance << ")";
    return o.str();
  }

  bool converged() const override { return is_static() && motion() < spec_.run.static_tolerance; }

  std::string end_check() const override {
    if (!is_static())
      return {};
    std::ostringstream m;
    m << "static run did not reach equilibrium by end_time = " << spec_.run.end_time
      << " s: motion measure " << motion() << " > tolerance " << spec_.run.static_tolerance
      << ". Raise <run end_time>, or check that the loads admit an equilibrium.";
    return m.str();
  }

  void close(const std::string& status) override {
    output_->set_status(status);
    output_->close();
    if (canopy_output_)
      canopy_output_->close();
  }

  void summarise(RunSummary& summary) const override {
    for (const StemChain& s : stems_)
      summary.stems.push_back(stem_summary(s));
  }

  void print_summary(std::ostream& out, const RunSummary& s) const override {
    if (s.status == RunStatus::Completed) {
      out << std::setprecision(6) << "kelp: completed at t = " << s.end_time << " s"
          << (s.static_converged ? " (static equilibrium reached)" : "") << " in "
          << std::setprecision(3) << s.wall_seconds << " s wall, " << s.frames << " frames\n";
    } else {
      out << std::setprecision(6) << "kelp: the output up to t = " << s.end_time
          << " s is complete and readable.\n";
    }
    for (const StemSummary& st : s.stems)
      print_stem_summary(out, st);
    out << "kelp: results in " << options_.output_dir << "/ (results.h5, results.xmf";
    for (const StemChain& stem : stems_)
      out << ", " << stem.name << "_tip.csv";
    for (const casefile::CanopySpec& c : spec_.canopies)
      out << ", " << c.name << ".csv";
    out << ")\n";
  }

  void print_header(std::ostream& out) const {
    out << "kelp: case '" << spec_.name << "' (" << spec_.file << "), "
        << (is_static() ? "static equilibrium by dynamic relaxation" : "dynamic") << ", "
        << stems_.size() << " stem(s), end time " << spec_.run.end_time << " s\n";
  }

 private:
  const casefile::CaseSpec& spec_;
  const RunOptions& options_;
  std::vector<StemChain> stems_;
  std::unique_ptr<io::RunOutput> output_;
  std::unique_ptr<io::CanopyOutput> canopy_output_;  // <canopy>.csv; null without canopies
  double t_ = 0.0;
};

}  // namespace

RunSummary run_case(const casefile::CaseSpec& spec, const RunOptions& options) {
  check_open_file_limit(spec, 1);
  StemScene scene(spec, options);
  if (options.progress)
    scene.print_header(*options.progress);
  CheckpointSettings checkpoints = checkpoint_settings(spec, options.output_dir);
  checkpoints.resume = options.resume;
  return run_loop(scene, spec.run.end_time, spec.run.output_interval, options.progress,
                  checkpoints);
}

}  // namespace kelp::app
