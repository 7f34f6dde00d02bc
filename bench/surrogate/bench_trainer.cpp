// bench_trainer: the time to train the whole KP-2 AeroDB (every table of a spec, libs/aero_fusion's train())
// beside the time scikit-learn takes for the same kriging fits in the same run (its GaussianProcessRegressor on
// the same training sets: every LF model, and every HF set alone, with the same number of optimiser starts and
// the same length-scale bounds; sklearn has no EHK, so the EHK's GLS on the LF models is not in its figure).
//   bench_trainer SPEC BASE_AERODB        (e.g. config/training/kp2-ehk.yaml build/data/kp2_aerodb.json)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include "vdt/aero_fusion/trainer.hpp"

namespace fs = std::filesystem;
using vdt::aero_fusion::ExtractOptions;

namespace {

void write_set(const fs::path& file, const vdt::surrogate::Dataset& d, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  std::ofstream out(file);
  out.precision(17);
  out << "# lower";
  for (Eigen::Index k = 0; k < lower.size(); ++k) out << " " << lower[k];
  out << "\n# upper";
  for (Eigen::Index k = 0; k < upper.size(); ++k) out << " " << upper[k];
  out << "\n";
  for (Eigen::Index i = 0; i < d.X.rows(); ++i) {
    for (Eigen::Index k = 0; k < d.X.cols(); ++k) out << d.X(i, k) << ",";
    out << d.y[i] << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: bench_trainer SPEC BASE_AERODB\n";
    return 64;
  }
  auto spec = vdt::aero_fusion::load_spec(argv[1]);
  spec.base = argv[2];
  const auto t0 = std::chrono::steady_clock::now();
  const auto result = vdt::aero_fusion::train(spec);
  const double ours = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const fs::path dir = fs::temp_directory_path() / ("bench_trainer_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  int sets = 0;
  std::set<std::string> written;
  for (const auto& g : spec.groups) {
    const bool base = g.term == vdt::aero::Term::kBase;
    const Eigen::VectorXd lower = base ? Eigen::Vector2d(spec.domain.alpha_min_rad, 0.0) : Eigen::VectorXd::Constant(1, spec.domain.alpha_min_rad);
    const Eigen::VectorXd upper = base ? Eigen::Vector2d(spec.domain.alpha_max_rad, spec.domain.beta_max_rad)
                                       : Eigen::VectorXd::Constant(1, spec.domain.alpha_max_rad);
    for (auto c : g.coefficients) {
      std::vector<std::string> names = g.low;
      names.push_back(g.high);
      for (const auto& n : names) {
        for (const auto& d : result.datasets) {
          if (d.spec.name != n) continue;
          const auto set = vdt::aero_fusion::extract(d, g.term, c, ExtractOptions{spec.holdout, false});
          if (set.y.maxCoeff() == set.y.minCoeff() || !written.insert(set.name).second) continue;
          write_set(dir / ("set" + std::to_string(sets++) + ".csv"), set, lower, upper);
        }
      }
    }
  }
  char command[1024];
  std::snprintf(command, sizeof command, "/usr/bin/python3 %s/bench/surrogate/sklearn_trainer_fits.py %s --starts %d --theta %g %g",
                VDT_SOURCE_DIR, dir.c_str(), spec.starts, spec.theta_lower, spec.theta_upper);
  FILE* pipe = ::popen(command, "r");
  double sklearn = -1.0;
  if (pipe) {
    if (std::fscanf(pipe, "%lf", &sklearn) != 1) sklearn = -1.0;
    ::pclose(pipe);
  }
  fs::remove_all(dir);
  std::printf("| what | seconds |\n|---|---|\n");
  std::printf("| libs/aero_fusion train(): %zu fused tables, %zu LF models, %u threads (wall) | %.2f |\n", result.models.size(),
              result.low_models.size(), result.threads, ours);
  std::printf("|   of which LF models / fused models | %.2f / %.2f |\n", result.low_seconds, result.high_seconds);
  if (sklearn >= 0)
    std::printf("| baseline: scikit-learn GaussianProcessRegressor, the same %d kriging training sets, %d starts, 2 jobs (wall) | %.2f |\n"
                "| ratio ours / scikit-learn | %.2f |\n",
                sets, spec.starts, sklearn, ours / sklearn);
  else
    std::printf("| baseline: scikit-learn | not run (python3 or sklearn missing) |\n");
  return 0;
}
