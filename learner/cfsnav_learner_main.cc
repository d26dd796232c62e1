// cfsnav-learner: replay, SAC+RAE+CFS training and policy broadcast for a fleet of actors
// (learner/learner.h). SIGTERM or SIGINT: checkpoint and exit 0.
//   build/bin/cfsnav-learner --config C [--run-dir DIR] [--fresh]
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <spdlog/spdlog.h>

#include "common/config/config_cli.h"
#include "common/config/config_text.h"
#include "common/metrics/run_layout.h"
#include "common/nn/tensor.h"
#include "common/util/atomic_file.h"
#include "common/util/run_dir_lock.h"
#include "common/util/stop_signal.h"
#include "learner/learner.h"

int main(int argc, char** argv) {
  using namespace cfsnav;
  FlagParser flags("cfsnav-learner", "Train SAC+RAE+CFS from the actors' experience; broadcast the policy.");
  CommonFlags common;
  AddCommonFlags(&flags, &common);
  std::string run_dir;
  learner::StartOptions start;
  flags.AddString("run-dir", &run_dir, "run directory (overrides learner.run_dir)");
  flags.AddBool("fresh", &start.fresh_over_corrupt,
                "when every checkpoint is corrupt, set them aside (<name>.corrupt) and start from update 0 "
                "(without it: refused, exit 2)");
  MainSpec spec{"learner", &flags, &common, nullptr, [&](const config::Config& loaded) -> Status {
                  config::Config cfg = loaded;
                  if (!run_dir.empty()) cfg.mutable_learner()->set_run_dir(run_dir);
                  std::error_code ec;
                  std::filesystem::create_directories(cfg.learner().run_dir(), ec);
                  if (ec)
                    return InvalidArgument("learner.run_dir = \"" + cfg.learner().run_dir() + "\": " + ec.message());
                  // Before anything in the run directory is touched.
                  CFSNAV_ASSIGN_OR_RETURN(const auto lock, RunDirLock::Acquire(cfg.learner().run_dir(), "learner"));
                  // What the run directory and every checkpoint record: the token is not in it.
                  const std::string text = EffectiveConfigText(WithSecretsRedacted(cfg));
                  // A file-size limit (RLIMIT_FSIZE) makes writes fail with EFBIG, handled as a
                  // full disk is, instead of killing the learner.
                  std::signal(SIGXFSZ, SIG_IGN);
                  if (const Status s = WriteFileAtomically(metrics::RunConfigPath(cfg.learner().run_dir()), text);
                      !s.ok()) {
                    spdlog::warn("{} (the run goes on; its config is in every checkpoint)", s.message());
                  }
                  const std::atomic<bool>& stop = InstallStopSignal();
                  nn::SetThreads(cfg.sac().num_threads());
                  CFSNAV_ASSIGN_OR_RETURN(auto learner, learner::Learner::Create(cfg, text, start));
                  spdlog::info("learner on {} (domain {}{})", cfg.learner().run_dir(), cfg.transport().domain_id(),
                               cfg.transport().security().enabled() ? ", DDS Security on" : "");
                  CFSNAV_RETURN_IF_ERROR(learner->Run(stop));
                  // Everything is on disk (final checkpoint, metrics). Exit without tearing DDS
                  // down: after a learner restart, Cyclone 0.10 was seen to block forever in
                  // dds_delete of the status reader (cluster test); peers notice by lease expiry.
                  spdlog::default_logger()->flush();
                  std::fflush(nullptr);
                  std::_Exit(0);
                }};
  return RunMain(spec, argc, argv);
}
