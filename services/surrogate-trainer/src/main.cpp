// surrogate-trainer: fuses the aerodynamic datasets by EHK into an AeroDB (libs/aero_fusion). Either one job from
// the command line (--spec FILE, a progress bar on the terminal) or, without --spec, a service that runs the
// jobs asked for by TrainingRequests on the bus, one at a time. Progress of every job, from either, is published
// as TrainingProgress (job, stage, table, percent, likelihood, ETA); the outcome is an Event.
#include <unistd.h>

#include <chrono>
#include <set>

#include "job.hpp"
#include "vdt/app/inbox.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/runtime/health.hpp"
#include "vdt/runtime/service.hpp"

namespace {
namespace msg = vdt::msg;
namespace fusion = vdt::aero_fusion;

msg::TrainingStage stage_of(fusion::Stage s) {
  switch (s) {
    case fusion::Stage::kLoading: return msg::TRAINING_STAGE_LOADING;
    case fusion::Stage::kFittingLow: return msg::TRAINING_STAGE_FITTING_LOW_FIDELITY;
    case fusion::Stage::kFittingHigh: return msg::TRAINING_STAGE_FITTING_HIGH_FIDELITY;
    case fusion::Stage::kValidating: return msg::TRAINING_STAGE_VALIDATING;
    case fusion::Stage::kWriting: return msg::TRAINING_STAGE_WRITING;
    case fusion::Stage::kDone: return msg::TRAINING_STAGE_DONE;
    case fusion::Stage::kFailed: return msg::TRAINING_STAGE_FAILED;
  }
  return msg::TRAINING_STAGE_FAILED;
}

// A spec path from the bus: relative to the spec folder and inside it, so that a request cannot make the
// trainer read or overwrite files elsewhere on its host.
std::optional<std::string> check_request_path(const std::string& path) {
  if (path.empty()) return "spec_path is empty";
  const std::filesystem::path p(path);
  if (p.is_absolute()) return "spec_path '" + path + "' is absolute; give it relative to the trainer's spec folder";
  for (const auto& part : p)
    if (part == "..") return "spec_path '" + path + "' leaves the trainer's spec folder";
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  std::string spec_option, job_option, base_option, output_option, report_option;
  std::vector<std::string> holdout_option;
  std::filesystem::path spec_dir = ".";
  vdt::runtime::ServiceDefinition service;
  service.name = "surrogate-trainer";
  service.description = "surrogate-trainer: fuses HF and LF aerodynamic datasets by EHK into an AeroDB";
  service.add_options = [&](CLI::App& cli) {
    cli.add_option("--spec", spec_option, "run this training spec now and exit (else: serve TrainingRequests)");
    cli.add_option("--base", base_option, "the base AeroDB the fused tables are written into (default: the spec's)");
    cli.add_option("--job-id", job_option, "the job id its progress is published under (default: the spec's name)");
    cli.add_option("--output", output_option, "the AeroDB written (default: the spec's output)");
    cli.add_option("--report-dir", report_option, "the report's folder (default: the spec's report_dir)");
    cli.add_option("--holdout", holdout_option,
                   "ALPHA_DEG:BETA_DEG of an HF case kept out of training and reported, repeatable; replaces the "
                   "spec's holdout list ('none' for an empty one)")
        ->check(CLI::Validator(
            [](std::string& item) {
              try {
                vdt::surrogate_trainer::parse_holdout({item});
                return std::string();
              } catch (const std::exception& e) {
                return std::string(e.what());
              }
            },
            "ALPHA_DEG:BETA_DEG"));
  };
  service.configure = [&](const vdt::config::Node& root) {
    if (auto s = root.find("surrogate_trainer")) {
      if (s->has("spec_dir")) spec_dir = s->get_path("spec_dir");
      if (s->has("base") && base_option.empty()) base_option = s->get_path("base").string();
    }
  };
  service.run = [&](vdt::runtime::ServiceContext& ctx) {
    vdt::surrogate_trainer::JobOverrides overrides;
    overrides.base = base_option;
    if (!spec_option.empty()) {  // the command line's job only: a request from the bus runs its spec as written
      overrides.output = output_option;
      overrides.report_dir = report_option;
      if (!holdout_option.empty()) overrides.holdout_rad = vdt::surrogate_trainer::parse_holdout(holdout_option);
    }
    vdt::bus::Writer<msg::TrainingProgress> progress_writer(ctx.bus(), vdt::bus::topics::training_progress);
    const std::string command_line = [&] {
      std::string c;
      for (int i = 0; i < argc; ++i) c += (i ? " " : "") + std::string(argv[i]);
      return c;
    }();
    auto run = [&](const std::string& job_id, const std::filesystem::path& spec, bool terminal) {
      vdt::surrogate_trainer::TerminalProgress bar(terminal && ::isatty(2));
      msg::TrainingProgress p;
      p.job_id(job_id);
      uint32_t count = 0;
      auto publish = [&](const fusion::Progress& f) {
        p.stamp_ns(vdt::runtime::wall_clock_ns());
        p.stage(stage_of(f.stage));
        p.coefficient(f.table.substr(0, 32));
        p.iteration(++count);
        p.log_likelihood(f.log_likelihood);
        p.fraction_done(f.fraction);
        p.eta_s(f.eta_s);
        p.detail(f.detail.substr(0, 256));
        progress_writer.write(p);
        if (terminal) bar.show(f);
      };
      ctx.log().info("training.started", {{"job", job_id}, {"spec", spec.string()}});
      try {
        const auto out = vdt::surrogate_trainer::run_job(spec, overrides, command_line, publish);
        publish({fusion::Stage::kDone, "", 1.0, 0.0, 0.0,
                 "wrote " + out.database.filename().string() + " (sha256:" + out.checksum.substr(0, 16) + "...)"});
        bar.finish();
        ctx.log().info("training.done", {{"job", job_id}, {"database", out.database.string()}, {"checksum", out.checksum},
                                         {"seconds", out.seconds}, {"report", out.report.string()}});
        ctx.event(msg::SEVERITY_INFO, "training.done",
                  job_id + ": wrote " + out.database.string() + " in " + std::to_string(out.seconds) + " s");
        if (terminal)
          std::cout << out.summary << "\nwrote " << out.database.string() << " (sha256:" << out.checksum << ")\nreport "
                    << out.report.string() << (out.advice.empty() ? "" : "\nCFD advice " + out.advice.string()) << "\n";
        return true;
      } catch (const std::exception& e) {
        bar.finish();
        publish({fusion::Stage::kFailed, "", p.fraction_done(), 0.0, -1.0, e.what()});
        ctx.log().error("training.failed", {{"job", job_id}, {"reason", e.what()}});
        ctx.event(msg::SEVERITY_ERROR, "training.failed", job_id + ": " + e.what());
        if (terminal) std::cerr << "surrogate-trainer: " << e.what() << "\n";
        return false;
      }
    };
    if (!spec_option.empty()) {
      const std::string job = job_option.empty() ? std::filesystem::path(spec_option).stem().string() : job_option;
      const bool ok = run(job, spec_option, true);
      progress_writer.wait_for_acknowledgments(std::chrono::seconds(2));
      return ok ? 0 : 1;
    }

    vdt::app::Inbox<msg::TrainingRequest> requests;  // a training takes minutes: never on the listener's thread
    vdt::bus::Reader<msg::TrainingRequest> reader(
        ctx.bus(), vdt::bus::topics::training_request, [&](const msg::TrainingRequest& r, const vdt::bus::SampleMeta& m) {
          if (m.valid_data) requests.post(r);
        });
    std::set<std::string> seen_jobs;
    while (!ctx.stop().wait_for(std::chrono::milliseconds(100))) {
      for (const auto& r : requests.take_all()) {
        const std::string job = r.job_id().c_str();
        auto refuse = [&](const std::string& why) {
          ctx.log().warn("training.refused", {{"job", job}, {"reason", why}});
          ctx.event(msg::SEVERITY_WARNING, "training.refused", job + ": " + why);
          msg::TrainingProgress p;
          p.job_id(r.job_id());
          p.stamp_ns(vdt::runtime::wall_clock_ns());
          p.stage(msg::TRAINING_STAGE_FAILED);
          p.eta_s(-1.0);
          p.detail(why.substr(0, 256));
          progress_writer.write(p);
        };
        if (job.empty()) {
          refuse("a training request needs a job_id");
          continue;
        }
        if (!seen_jobs.insert(job).second) {
          refuse("job id '" + job + "' was used before");
          continue;
        }
        if (auto why = check_request_path(r.spec_path().c_str())) {
          refuse(*why);
          continue;
        }
        run(job, spec_dir / r.spec_path().c_str(), false);
      }
    }
    return 0;
  };
  return vdt::runtime::run_service(argc, argv, service);
}
