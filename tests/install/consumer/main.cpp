// Uses the installed kelp: runs the shipped static cantilever through kelp::app and checks its
// tip deflection against Euler-Bernoulli, w(L) = q L^4 / (8 E I); compiles an SPH fluid model
// through kelp::sph and checks the smoothing length h = coefh sqrt(3) dp (3D).
#include <cmath>
#include <cstdio>
#include <string>

#include "app/stem_run.hpp"
#include "casefile/parser.hpp"
#include "sph/model.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer CASE.xml OUT_DIR\n");
    return 2;
  }
  const kelp::casefile::CaseSpec spec = kelp::casefile::parse_case_file(argv[1], {});
  kelp::app::RunOptions options;
  options.output_dir = argv[2];
  const kelp::app::RunSummary summary = kelp::app::run_case(spec, options);
  const kelp::mb::RodSpec& rod = spec.stems.at(0).rod;
  const double q = spec.stems.at(0).line_load->q;
  const double exact = q * std::pow(rod.length, 4) / (8.0 * rod.bending_stiffness());
  const double tip = std::abs(summary.stems.at(0).tip_displacement.z());
  std::printf("tip deflection %.6g m, Euler-Bernoulli %.6g m (%+.3f %%)\n", tip, exact,
              100.0 * (tip / exact - 1.0));
  kelp::sph::FluidOptions<3> fluid;
  fluid.dp = 0.01;
  fluid.coefh = 1.2;
  fluid.h_swl = 0.35;
  const kelp::sph::FluidModel<3> model = kelp::sph::make_fluid_model(fluid);
  const double h = 1.2 * std::sqrt(3.0) * 0.01;
  std::printf("h = %.6g m (coefh sqrt(3) dp = %.6g m)\n", model.h, h);
  const bool ok = summary.status == kelp::app::RunStatus::Completed &&
                  std::abs(tip / exact - 1.0) < 1e-3 && std::abs(model.h / h - 1.0) < 1e-12;
  return ok ? 0 : 1;
}
