// cfsnav-export: a trained policy as a file another program loads (flight/).
//   build/bin/cfsnav-export --checkpoint RUN [--out policy.onnx] [--format onnx|raw] [--batch 1]
// RUN is a checkpoint file or a run directory (its newest valid checkpoint). onnx: the
// deterministic actor as an ONNX model (onnx_export.h); raw: a flat float32 file with a JSON
// header (raw_policy_file.h). Prints what it wrote. Bad input (a flag, a corrupt checkpoint): one
// line and exit 2.
#include <filesystem>
#include <iostream>
#include <string>

#include "common/policy/policy.h"
#include "common/util/atomic_file.h"
#include "common/util/flags.h"
#include "flight/onnx_export.h"
#include "flight/policy_metadata.h"
#include "flight/policy_runtime.h"
#include "flight/raw_policy_file.h"

int main(int argc, char** argv) {
  using namespace cfsnav;
  FlagParser flags("cfsnav-export", "Writes a trained policy as an ONNX model or a raw float32 file.");
  std::string checkpoint, out, format = "onnx";
  int64_t batch = 1;
  flags.AddString("checkpoint", &checkpoint, "a checkpoint file or a run directory (its newest valid checkpoint)");
  flags.AddString("out", &out, "the file to write (default policy.onnx, or policy.raw for --format raw)");
  flags.AddString("format", &format, "onnx or raw (default onnx)");
  flags.AddInt(
      "batch", &batch, {0, 4096},
      "onnx: UAVs per call the model declares (default 1); 0: a symbolic batch, which OpenCV 4.6 cannot import");
  const Status parsed = flags.Parse(argc, argv);
  const auto fail = [](const std::string& message) { return std::cerr << message << "\n", 2; };
  if (!parsed.ok()) return fail(parsed.message());
  if (flags.help_requested()) return std::cout << flags.Usage(), 0;
  if (checkpoint.empty()) return fail("--checkpoint is required (see --help)");
  if (format != "onnx" && format != "raw") return fail("--format = \"" + format + "\": must be onnx or raw");
  if (out.empty()) out = format == "onnx" ? "policy.onnx" : "policy.raw";
  auto checkpoint_policy = checkpoint::LoadCheckpointPolicy(checkpoint);
  if (!checkpoint_policy.ok()) return fail(checkpoint_policy.status().message());
  auto runtime = flight::PolicyRuntime::Create(*std::move(checkpoint_policy));
  if (!runtime.ok()) return fail(runtime.status().message());
  std::string bytes;
  if (format == "onnx") {
    auto model = flight::OnnxModelBytes(**runtime, static_cast<int>(batch));
    if (!model.ok()) return std::cerr << model.status().message() << "\n", 1;
    bytes = *std::move(model);
  } else {
    bytes = flight::RawPolicyBytes(**runtime);
  }
  const Status written = WriteFileAtomically(out, bytes);
  if (!written.ok()) return fail("--out = " + out + ": " + written.message());
  const checkpoint::CheckpointPolicy& s = (*runtime)->source();
  const auto open = flight::MaskOpenFraction((*runtime)->policy().DeterministicMasks());
  const flight::ObservationShape shape = (*runtime)->shape();
  std::cout << "wrote " << out << " (" << format << ", " << bytes.size() << " bytes) from " << s.source << " at update "
            << s.updates << ": depth " << shape.frames << "x" << shape.height << "x" << shape.width << " m, "
            << (open ? "CFS masks open " + std::to_string(*open) : std::string("SAC+RAE (no CFS)")) << "\n";
  return 0;
}
