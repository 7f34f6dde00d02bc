// kp2-viscous-lattice: the KP-2's viscous-lattice dataset (docs/VISCOUS_LATTICE.md). Reads the geometry and the
// XFOIL polars, builds the one-horseshoe-per-strip lattice, solves a Latin hypercube in alpha x beta, a 1-deg
// alpha sweep at beta 0 and rate/control samples, writes a vdt-aero-dataset file and prints the summary figures.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include <Eigen/Dense>

#include "vdt/aero_data/dataset.hpp"
#include "vdt/aero_data/geometry_header.hpp"
#include "vdt/aero_data/io.hpp"
#include "vdt/aero_data/sampling.hpp"
#include "vdt/geometry/geometry.hpp"
#include "vdt/viscous_lattice/solver.hpp"
#include "vdt/vlm/dataset_site.hpp"

namespace {

using namespace vdt;
constexpr double kDeg = std::numbers::pi / 180.0;

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Counts {
  int converged = 0, unconverged = 0, newton = 0, extrapolated = 0, clamped = 0;
  long iterations = 0;
};

aero_data::Sample sample_of(const vlm::FlightCondition& fc, const viscous_lattice::Result& r, double speed,
                            Counts& n) {
  using aero_data::Column;
  aero_data::Sample s = vlm::site_of(fc);
  s.set(Column::kSpeed, speed);
  std::ostringstream note;
  note << "it " << r.iterations << " (newton " << r.newton_iterations << "), residual " << r.residual;
  if (r.extrapolated_strips > 0) note << ", " << r.extrapolated_strips << " strips on Viterna points";
  if (r.re_clamped_strips > 0) note << ", " << r.re_clamped_strips << " strips Re clamped";
  n.iterations += r.iterations;
  if (r.newton_iterations > 0) ++n.newton;
  if (r.re_clamped_strips > 0) ++n.clamped;
  if (!r.converged || !r.c.allFinite()) {
    ++n.unconverged;
    s.quality = aero_data::Quality::kUnconverged;
  } else {
    ++n.converged;
    s.quality = r.extrapolated_strips > 0 ? aero_data::Quality::kExtrapolated : aero_data::Quality::kConverged;
    if (r.extrapolated_strips > 0) ++n.extrapolated;
  }
  if (r.c.allFinite()) {
    s.set(Column::kCL, r.CL());
    s.set(Column::kCD, r.CD());
    s.set(Column::kCm, r.Cm());
    s.set(Column::kCY, r.CY());
    s.set(Column::kCl, r.Cl());
    s.set(Column::kCn, r.Cn());
  }
  s.note = note.str();
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"kp2-viscous-lattice: the KP-2 viscous-lattice dataset (docs/VISCOUS_LATTICE.md)"};
  std::string geometry_file = "config/vehicles/kp2-geometry.yaml";
  std::string polar_dir = "data/aero/polars";
  std::string out_dir = "data/aero/viscous-lattice";
  int samples = 1200;
  unsigned seed = 12;
  viscous_lattice::Options o;
  o.lattice.spanwise = 24;
  int plate = 10;
  bool rates = true;
  app.add_option("-g,--geometry", geometry_file, "vdt-geometry file")->check(CLI::ExistingFile);
  app.add_option("-p,--polars", polar_dir, "folder of vdt-airfoil-polar *.json files")->check(CLI::ExistingDirectory);
  app.add_option("-o,--output-dir", out_dir, "folder for kp2-viscous-lattice.csv");
  app.add_option("-n,--samples", samples, "Latin-hypercube samples in alpha [-20, 30] deg x beta [0, 20] deg");
  app.add_option("--seed", seed, "Latin-hypercube seed");
  app.add_option("--spanwise", o.lattice.spanwise, "spanwise strips per wing side");
  app.add_option("--plate-spanwise", plate, "spanwise strips per tip plate");
  app.add_option("--speed", o.airspeed_mps, "airspeed for the Reynolds numbers, m/s");
  app.add_option("--relaxation", o.relaxation, "first-stage relaxation factor w");
  app.add_option("--max-iterations", o.max_iterations, "first-stage iterations");
  app.add_option("--newton-iterations", o.newton_iterations, "damped-Newton iterations after a failed first stage");
  app.add_option("--tolerance", o.tolerance, "max |gamma_new - gamma| / max |gamma|");
  app.add_option("--artificial-viscosity", o.artificial_viscosity,
                 "Chattot's spanwise artificial viscosity on strips past stall (0: none)");
  app.add_flag("!--no-rates", rates, "skip the rate and control samples");
  CLI11_PARSE(app, argc, argv);
  o.lattice.spanwise_by_surface["tip_plate"] = plate;

  try {
    const auto geom = geometry::Geometry::load_file(geometry_file);
    auto polars = viscous_lattice::load_polar_directory(polar_dir);
    const auto sources = polars.sources;
    const double t0 = now_s();
    const viscous_lattice::Solver solver(geom, std::move(polars), o);
    const double t_setup = now_s() - t0;
    const auto& ref = solver.lattice().reference;
    std::printf("KP-2 viscous lattice: %zu strips (%d per wing side, %d per tip plate), S %.4f m^2, b %.3f m, "
                "c %.4f m, A %.3f, V %.1f m/s; setup %.3f s\n",
                solver.strips(), o.lattice.spanwise, plate, ref.area_m2, ref.span_m, ref.chord_m, ref.aspect_ratio(),
                o.airspeed_mps, t_setup);

    std::vector<aero_data::Sample> out;
    Counts lhs_n, all_n;
    const double t1 = now_s();
    for (const auto& site : aero_data::latin_hypercube_sites(samples, seed)) {
      const vlm::FlightCondition fc = vlm::condition_of(site);
      out.push_back(sample_of(fc, solver.solve(fc), o.airspeed_mps, lhs_n));
    }
    const double per_sample = (now_s() - t1) / samples;
    all_n = lhs_n;

    // The 1-deg alpha sweep at beta 0 (the comparison figure), each point seeded from the previous one (XFLR5's
    // sequence): it follows the attached branch up through the stall.
    std::vector<double> sa, scl, scd, scm;
    const viscous_lattice::Result* prev = nullptr;
    viscous_lattice::Result last;
    for (int a = -20; a <= 30; ++a) {
      vlm::FlightCondition fc;
      fc.alpha_rad = a * kDeg;
      viscous_lattice::Result r = solver.solve(fc, prev && prev->converged ? &prev->gamma : nullptr);
      out.push_back(sample_of(fc, r, o.airspeed_mps, all_n));
      sa.push_back(a);
      scl.push_back(r.CL());
      scd.push_back(r.CD());
      scm.push_back(r.Cm());
      last = r;
      prev = &last;
    }
    if (rates) {
      for (const auto& site : aero_data::derivative_probe_sites()) {
        const vlm::FlightCondition s = vlm::condition_of(site);
        out.push_back(sample_of(s, solver.solve(s), o.airspeed_mps, all_n));
      }
    }

    // Summary figures from the sweep: linear fit over -4..6 deg, CLmax, Cm_alpha, drag polar fit over -4..8 deg.
    auto fit_line = [](const std::vector<double>& x, const std::vector<double>& y) {
      const double n = static_cast<double>(x.size());
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      for (std::size_t i = 0; i < x.size(); ++i) sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
      const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
      return std::pair{(sy - b * sx) / n, b};
    };
    std::vector<double> la, lcl, lcm, pcl2, pcd;
    for (std::size_t i = 0; i < sa.size(); ++i) {
      if (sa[i] >= -4 && sa[i] <= 6) la.push_back(sa[i] * kDeg), lcl.push_back(scl[i]), lcm.push_back(scm[i]);
      if (sa[i] >= -4 && sa[i] <= 8) pcl2.push_back(scl[i] * scl[i]), pcd.push_back(scd[i]);
    }
    const auto [cl0, cla] = fit_line(la, lcl);
    const auto [cm0, cma] = fit_line(la, lcm);
    const auto [cd0, k] = fit_line(pcl2, pcd);
    const double e = 1.0 / (std::numbers::pi * ref.aspect_ratio() * k);
    std::size_t imax = 0;
    for (std::size_t i = 0; i < scl.size(); ++i)
      if (scl[i] > scl[imax]) imax = i;

    aero_data::Dataset ds;
    ds.header = aero_data::geometry_header(geom, "kp2-viscous-lattice", "viscous-lattice", aero_data::Fidelity::kLow);
    std::ostringstream cmd;
    cmd << "build/bin/kp2-viscous-lattice --geometry " << geometry_file << " --polars " << polar_dir
        << " --output-dir " << out_dir << " --samples " << samples << " --seed " << seed << " --spanwise "
        << o.lattice.spanwise << " --plate-spanwise " << plate << " --speed " << o.airspeed_mps << " --relaxation "
        << o.relaxation << " --max-iterations " << o.max_iterations << " --newton-iterations " << o.newton_iterations
        << " --tolerance " << o.tolerance << " --artificial-viscosity " << o.artificial_viscosity
        << (rates ? "" : " --no-rates");
    ds.header.command = cmd.str();
    ds.header.description =
        "Viscous (nonlinear) vortex lattice, Vortex Step Method (libs/viscous_lattice): one horseshoe per strip of "
        "the vdt::vlm lattice (both wings and tip plates, shared junction nodes, wake along body x), effective alpha "
        "at 3/4 chord from all induced velocities minus the own 2-D bound vortex, circulation from the XFOIL polars "
        "(Viterna-Corrigan beyond XFOIL's range) interpolated in log Re, controls as a Glauert shift tau*delta of "
        "the polar. CD = near-field induced + profile drag; Cm includes the section cm. Mach 0. quality: "
        "unconverged (iteration failed), extrapolated (some strip on Viterna points: post-stall, low confidence), "
        "converged. Rows: LHS, then a 1-deg alpha sweep at beta 0 (continuation), then rate/control samples "
        "(p_hat 0.05, q_hat 0.02, r_hat 0.1, deflections 5 deg, alpha -20..30 step 2, beta 0).";
    ds.header.set_provenance("lattice.strips", std::to_string(solver.strips()));
    ds.header.set_provenance("lattice.spanwise_wing", std::to_string(o.lattice.spanwise));
    ds.header.set_provenance("lattice.spanwise_tip_plate", std::to_string(plate));
    ds.header.set_provenance("airspeed_mps", aero_data::format_double(o.airspeed_mps));
    ds.header.set_provenance("kinematic_viscosity_m2ps", aero_data::format_double(o.kinematic_viscosity_m2ps));
    ds.header.set_provenance("iteration", "preconditioned fixed point gamma += w J_lin^-1 (gamma_new - gamma), w " +
                                              aero_data::format_double(o.relaxation) + " halved on growth to " +
                                              aero_data::format_double(o.min_relaxation) + ", max " +
                                              std::to_string(o.max_iterations) + "; then damped Newton max " +
                                              std::to_string(o.newton_iterations) + "; tolerance " +
                                              aero_data::format_double(o.tolerance) +
                                              "; Chattot artificial viscosity " +
                                              aero_data::format_double(o.artificial_viscosity) + " past stall");
    for (const auto& s : sources)
      ds.header.set_provenance("polar." + std::filesystem::path(s.file).filename().string(), "sha256 " + s.sha256);
    ds.header.set_provenance("sampling", "Latin hypercube alpha [-20,30] deg x beta [0,20] deg, seed " +
                                             std::to_string(seed) + ", " + std::to_string(samples) + " samples");
    auto counts = [](const Counts& c) {
      return std::to_string(c.converged) + " converged (" + std::to_string(c.extrapolated) + " of them on Viterna "
             "points), " + std::to_string(c.unconverged) + " unconverged, " + std::to_string(c.newton) +
             " needed Newton, " + std::to_string(c.clamped) + " with Re clamped, " + std::to_string(c.iterations) +
             " iterations";
    };
    ds.header.set_provenance("convergence.lhs", counts(lhs_n));
    ds.header.set_provenance("convergence.all", counts(all_n));
    ds.header.set_provenance("time.setup_s", aero_data::format_double(t_setup));
    ds.header.set_provenance("time.per_sample_s", aero_data::format_double(per_sample));
    ds.samples = std::move(out);
    ds.columns = aero_data::columns_for(ds.samples);
    std::filesystem::create_directories(out_dir);
    aero_data::write_dataset(std::filesystem::path(out_dir) / "kp2-viscous-lattice.csv", ds);

    std::printf("LHS: %s\nall: %s\n", counts(lhs_n).c_str(), counts(all_n).c_str());
    std::printf("time per sample %.2f ms (LHS, %d samples)\n", 1e3 * per_sample, samples);
    std::printf("alpha sweep at beta 0 (per rad): CL0 %.4f  CL_alpha %.4f  Cm0 %.4f  Cm_alpha %.4f  (fit -4..6 deg)\n",
                cl0, cla, cm0, cma);
    std::printf("  CLmax %.4f at alpha %.0f deg; CL(%.0f) %.4f\n", scl[imax], sa[imax], sa.back(), scl.back());
    std::printf("  drag polar fit -4..8 deg: CD0 %.5f  Oswald e %.4f (A %.3f)\n", cd0, e, ref.aspect_ratio());
    std::printf("  alpha  CL      CD       Cm\n");
    for (std::size_t i = 0; i < sa.size(); i += 2)
      std::printf("  %5.0f %7.4f %8.5f %8.4f\n", sa[i], scl[i], scd[i], scm[i]);
    std::printf("wrote %s/kp2-viscous-lattice.csv (%zu samples)\n", out_dir.c_str(), ds.samples.size());
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "kp2-viscous-lattice: %s\n", ex.what());
    return 1;
  }
  return 0;
}
