#include "deploy/validation_runner.h"

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <iostream>

#include "common/checkpoint/checkpoint_store.h"
#include "common/metrics/run_layout.h"
#include "common/metrics/validation_log.h"

namespace cfsnav::deploy {
namespace {}  // namespace

ValidationRunner::ValidationRunner(ValidationOptions options) : options_(std::move(options)) {
  for (const metrics::ValidationResult& v : metrics::ReadValidationLog(metrics::ValidationLogPath(options_.run_dir))) {
    last_validated_ = std::max(last_validated_, v.update);
  }
  if (!enabled()) return;
  // A stopped launcher's queue: its pins past the last validation; older ones are leftovers.
  const checkpoint::CheckpointStore store(options_.run_dir, 1);
  for (const std::string& pinned : store.ListPinned()) {
    const int64_t updates = *checkpoint::CheckpointStore::UpdatesOfName(pinned);
    if (updates <= last_validated_) {
      checkpoint::CheckpointStore::Unpin(pinned);
      continue;
    }
    queue_.push_back({updates, store.PathOf(updates), pinned});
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

bool ValidationRunner::Enqueue(const std::string& checkpoint, int64_t updates) {
  const Expected<std::string> pinned = checkpoint::CheckpointStore(options_.run_dir, 1).Pin(checkpoint);
  if (!pinned.ok()) return false;  // deleted since it was listed
  queue_.push_back({updates, checkpoint, *pinned});
  return true;
}

void ValidationRunner::QueueNew() {
  const int64_t every = options_.every_updates;
  for (const std::string& file : checkpoint::CheckpointStore(options_.run_dir, 1).List()) {
    const int64_t updates = *checkpoint::CheckpointStore::UpdatesOfName(file);
    const int64_t next = (QueueEnd() / every + 1) * every;  // the next grid point
    if (updates < next) continue;
    if (updates > next) {
      std::cout << "cfsnav-launch: the checkpoint at " << next
                << " updates was deleted before it could be pinned (checkpoint.keep_last); validating " << file
                << " in its place\n";
    }
    Enqueue(file, updates);
  }
}

void ValidationRunner::StartNext() {
  if (queue_.empty()) return;
  Queued next = std::move(queue_.front());
  queue_.pop_front();
  last_validated_ = next.updates;  // tried: a validation that fails is not retried on the same one
  std::vector<std::string> argv = {options_.eval_binary, "--validate", options_.run_dir, "--checkpoint", next.pinned};
  argv.insert(argv.end(), options_.shared_args.begin(), options_.shared_args.end());
  auto started = Subprocess::Exec(
      argv, {.output_file = "", .environment = {}, .stop_with_parent = true, .niceness = options_.niceness});
  if (!started.ok()) {
    std::cout << "cfsnav-launch: cannot start the validation: " << started.status().message() << "\n";
    checkpoint::CheckpointStore::Unpin(next.pinned);
    return;
  }
  std::cout << "cfsnav-launch: validating " << next.checkpoint << " (nice " << options_.niceness;
  if (!queue_.empty()) std::cout << "; " << queue_.size() << " more queued";
  std::cout << ")\n";
  running_ = std::move(next);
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
    if (!keep_pinned_ || exit->clean()) checkpoint::CheckpointStore::Unpin(running_.pinned);
  }
}

void ValidationRunner::WaitForRunning() {
  while (process_) {
    Subprocess* const one[] = {&*process_};
    WaitForOutput(one, std::chrono::milliseconds(200));
    Drain();
  }
}

void ValidationRunner::Poll(bool may_start) {
  if (!enabled()) return;
  Drain();
  QueueNew();
  if (!process_ && may_start) StartNext();
}

void ValidationRunner::Finish(bool validate_last) {
  if (!enabled()) return;
  if (!validate_last) {
    keep_pinned_ = true;  // the queue and a killed validation's checkpoint wait for the next launcher
    if (process_) process_->Signal(SIGTERM);
    WaitForRunning();
    return;
  }
  WaitForRunning();
  QueueNew();
  while (!queue_.empty()) {
    StartNext();
    WaitForRunning();
  }
  const std::vector<std::string> files = checkpoint::CheckpointStore(options_.run_dir, 1).List();
  if (files.empty()) return;
  const int64_t updates = *checkpoint::CheckpointStore::UpdatesOfName(files.back());
  if (updates > last_validated_ && Enqueue(files.back(), updates)) {
    StartNext();
    WaitForRunning();
  }
}

}  // namespace cfsnav::deploy
