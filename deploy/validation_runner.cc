#include "deploy/validation_runner.h"

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <iostream>

#include "common/checkpoint/checkpoint_store.h"
#include "common/metrics/validation_log.h"

namespace cfsnav::deploy {
namespace {

std::string EvalLog(const std::string& run_dir) { return run_dir + "/eval.jsonl"; }

}  // namespace

ValidationRunner::ValidationRunner(ValidationOptions options) : options_(std::move(options)) {
  for (const metrics::ValidationResult& v : metrics::ReadValidationLog(EvalLog(options_.run_dir))) {
    last_validated_ = std::max(last_validated_, v.update);
  }
}

Status ValidationRunner::Check() const {
  if (!enabled()) return Status::Ok();
  std::vector<std::string> argv = {options_.eval_binary, "--validate", options_.run_dir, "--dry-run"};
  argv.insert(argv.end(), options_.shared_args.begin(), options_.shared_args.end());
  CFSNAV_ASSIGN_OR_RETURN(Subprocess check, Subprocess::Exec(argv));
  const Expected<ExitStatus> exit = check.Wait(std::chrono::seconds(60));
  std::vector<std::string> lines;
  while (check.ReadLines(&lines)) {
  }
  if (!exit.ok()) return exit.status();
  if (exit->clean()) return Status::Ok();
  std::string said;
  for (const std::string& line : lines) said += (said.empty() ? "" : "; ") + line;
  return InvalidArgument("the eval section is refused (" + exit->ToString() + "): " + said);
}

std::optional<std::string> ValidationRunner::Due(bool run_ended) const {
  const std::vector<std::string> files = checkpoint::CheckpointStore(options_.run_dir, 1).List();
  if (files.empty()) return std::nullopt;
  const std::optional<int64_t> updates = checkpoint::CheckpointStore::UpdatesOfName(files.back());
  const int64_t due_at = last_validated_ + (run_ended ? 1 : options_.every_updates);
  if (!updates || *updates < due_at) return std::nullopt;
  return files.back();
}

void ValidationRunner::Start(const std::string& checkpoint, int64_t updates) {
  const Expected<std::string> pinned = checkpoint::CheckpointStore(options_.run_dir, 1).Pin(checkpoint);
  if (!pinned.ok()) return;   // deleted since it was listed: the next Poll takes the newer one
  last_validated_ = updates;  // tried: a validation that fails is not retried on the same one
  std::vector<std::string> argv = {options_.eval_binary, "--validate", options_.run_dir, "--checkpoint", *pinned};
  argv.insert(argv.end(), options_.shared_args.begin(), options_.shared_args.end());
  auto started = Subprocess::Exec(
      argv, {.output_file = "", .environment = {}, .stop_with_parent = true, .niceness = options_.niceness});
  if (!started.ok()) {
    std::cout << "cfsnav-launch: cannot start the validation: " << started.status().message() << "\n";
    checkpoint::CheckpointStore::Unpin(*pinned);
    return;
  }
  pinned_ = *pinned;
  std::cout << "cfsnav-launch: validating " << checkpoint << " (nice " << options_.niceness << ")\n";
  process_ = std::move(*started);
}

void ValidationRunner::Drain() {
  if (!process_) return;
  const auto print = [this] {
    std::vector<std::string> lines;
    process_->ReadLines(&lines);
    for (const std::string& line : lines) std::cout << "[eval] " << line << "\n";
  };
  print();
  if (const auto exit = process_->TryWait()) {
    print();
    if (!exit->clean()) std::cout << "cfsnav-launch: the validation ended with " << exit->ToString() << "\n";
    process_.reset();
    checkpoint::CheckpointStore::Unpin(pinned_);
  }
}

void ValidationRunner::Poll(bool may_start) {
  if (!enabled()) return;
  Drain();
  if (process_ || !may_start) return;
  if (const auto due = Due(/*run_ended=*/false)) Start(*due, *checkpoint::CheckpointStore::UpdatesOfName(*due));
}

void ValidationRunner::Finish(bool validate_last) {
  if (!enabled()) return;
  if (process_ && !validate_last) process_->Signal(SIGTERM);
  const auto wait = [this] {
    while (process_) {
      Subprocess* const one[] = {&*process_};
      WaitForOutput(one, std::chrono::milliseconds(200));
      Drain();
    }
  };
  wait();
  if (!validate_last) return;
  if (const auto due = Due(/*run_ended=*/true)) {
    Start(*due, *checkpoint::CheckpointStore::UpdatesOfName(*due));
    wait();
  }
}

}  // namespace cfsnav::deploy
