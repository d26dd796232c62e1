// Checkpoints of one run directory: <run_dir>/checkpoints/ckpt-<updates, 12 digits>.pb.
// Write() serialises, adds a CRC32 of the payload, and commits the file by the run directory's
// rule (common/util/atomic_file.h: a crash leaves either the old or the new file whole); then it
// deletes all but the newest keep_last. A failed write (a full disk) leaves every
// earlier checkpoint as it was. LoadNewestValid() returns the newest file that parses, whose
// CRC matches and whose values are all finite, skipping corrupt ones with a warning naming
// each; when every file is corrupt it says so (kDataLoss) rather than "none" (kNotFound), and
// SetAsideCorrupt() renames them to <name>.corrupt, kept but out of List() and keep-last's
// reach, so that a fresh start's low-numbered checkpoints are not deleted as the oldest. <run_dir>/checkpoints/best.pb
// is the one the run's validation chose (cfsnav-eval --validate, WriteBest): not a ckpt- name,
// so neither List() nor the keep-last rule sees it; nor a pinned-*.pb (Pin).
// Thread-compatible: one checkpointer thread per run directory.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "checkpoint.pb.h"
#include "common/util/status.h"

namespace cfsnav::checkpoint {

class CheckpointStore {
 public:
  CheckpointStore(std::string run_dir, int keep_last);

  Status Write(const Payload& payload);
  // The newest checkpoint that reads and verifies (corrupt ones are skipped with a warning);
  // `loaded_path` and `crc32`, when given, receive its file name and CRC. kNotFound: no
  // checkpoint file; kDataLoss: every one is corrupt (the message names each and why).
  Expected<Payload> LoadNewestValid(std::string* loaded_path = nullptr, uint32_t* crc32 = nullptr) const;
  // Renames every checkpoint that does not read and verify to <name>.corrupt; the new names.
  Expected<std::vector<std::string>> SetAsideCorrupt() const;
  static constexpr std::string_view kCorruptSuffix = ".corrupt";
  // Checkpoint files present, oldest first.
  std::vector<std::string> List() const;
  // The name the checkpoint at `updates` has (or had) in this store.
  std::string PathOf(int64_t updates) const;
  const std::string& directory() const { return dir_; }

  std::string BestPath() const;
  // Commits a checkpoint file's bytes (checked to parse and verify first) as best.pb.
  Status WriteBest(std::string_view checkpoint_bytes) const;
  // A second name for a checkpoint file, <dir>/pinned-<updates>.pb (a hard link), that the
  // keep-last rule neither lists nor deletes: a reader that starts later (the launcher's
  // validation) still finds it. kNotFound when the file is gone already. Unpin removes it.
  Expected<std::string> Pin(const std::string& checkpoint_file) const;
  static void Unpin(const std::string& pinned);
  // Pinned files present (a launcher that stopped left them for its successor), oldest first.
  std::vector<std::string> ListPinned() const;
  // The update count a checkpoint file's name (ckpt- or pinned-) carries; nullopt for a name
  // that is not one.
  static std::optional<int64_t> UpdatesOfName(const std::string& path);

 private:
  std::string dir_;
  int keep_last_;
};

// Reads and verifies one checkpoint file (CRC, parse); the error names the file. `crc32`, when
// given, receives the file's CRC of its payload.
Expected<Payload> ReadCheckpoint(const std::string& path, uint32_t* crc32 = nullptr);
// The same on a file's bytes (what ReadCheckpoint does after reading; the fuzzer's entry):
// `name` names them in the error.
Expected<Payload> ParseCheckpoint(std::string_view bytes, const std::string& name, uint32_t* crc32 = nullptr);

}  // namespace cfsnav::checkpoint
