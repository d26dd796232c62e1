// cfsnav-bench-learner: the learner's update and the actors' inference, against single-thread
// SGEMM measured in the same run and, with --torch-ref, against PyTorch running the same
// networks and update (../shared/reference/sac_rae_torch.py) in the same invocation.
//
//   build/bin/cfsnav-bench-learner [--torch-ref] [--steps N] [--threads T] [--smoke] [--profile [--config C]]
//
// --profile prints, instead, where the fused update's and the 8-UAV inference's time goes,
// layer by layer, forward and backward (nn::LayerProfile), in each precision; with --config,
// for that config's networks, update options and batch size (the quick start's, say).
//
// Each case runs in float32 and, where the CPU has AVX-512 BF16, in bf16 (sac.precision BF16,
// common/nn/bf16.h), against a bf16 GEMM (oneDNN) measured in the same run. Times are the
// median of 3 repetitions: single runs here move by about 20 %.
// PyTorch runs on whatever libblas.so.3 is: install libopenblas0-pthread first (with netlib's
// reference BLAS, Debian's fallback, its update took 5-6x longer here).
//
// One benchmark iteration of an update case is two updates, one with and one without the actor
// and target step (actor_update_every = target_update_every = 2), so time per iteration / 2 is
// the amortised update, the figure sac_rae_torch.py reports as amortized_ms. FLOPs are counted
// by the layers themselves (nn::FlopCounter), of what the update really computes.
#include <benchmark/benchmark.h>
#include <Eigen/Core>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <regex>
#include <string>

#include "common/config/config_loader.h"
#include "common/nn/bf16.h"
#include "common/nn/layer_profile.h"
#include "common/policy/policy.h"
#include "common/util/flags.h"
#include "common/util/memory.h"
#include "learner/sac/sac_agent.h"
#include "tests/bench/bench_support.h"
#include "tests/support/random_batch.h"

namespace {

using namespace cfsnav;

struct UpdateCase {
  int image = 64;
  int frames = 3;
};

policy::PolicySpec PaperSpec(const UpdateCase& c, bool smoke) {
  policy::PolicySpec s;
  s.observation = {.frames = c.frames, .height = c.image, .width = c.image, .depth_bits = 8};
  // Like for like with the reference: CFS (MLP width 64) on the actor input and first hidden layer.
  s.cfs.on_visual_latent = false;
  s.cfs.on_actor_input = true;
  s.cfs.on_hidden1 = true;
  if (smoke) {
    s.hidden_dim = 32;
    s.num_filters = 4;
  }
  return s;
}

void BM_Sgemm(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const nn::Mat a = nn::Mat::Random(n, n), b = nn::Mat::Random(n, n);
  nn::Mat c(n, n);
  for (auto _ : state) {
    c.noalias() = a * b;
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["GFLOP/s"] = benchmark::Counter(2.0 * n * n * n * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

// The bf16 peak: what the bf16 mode's products can reach, rounding their operands included.
void BM_GemmBf16(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const nn::Mat a = nn::Mat::Random(n, n), b = nn::Mat::Random(n, n);
  nn::Mat c(n, n);
  for (auto _ : state) {
    nn::bf16::MatMul(a.data(), false, b.data(), false, n, n, n, c.data(), false);
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["GFLOP/s"] = benchmark::Counter(2.0 * n * n * n * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Update(benchmark::State& state, UpdateCase c, bool smoke, bool fused, nn::Precision precision) {
  const auto spec = PaperSpec(c, smoke);
  learner::sac::SacAgent agent(spec, learner::sac::SacOptions{.fused_encoder_update = fused, .precision = precision},
                               1);
  const learner::sac::Batch batch = testing::RandomBatch(spec, smoke ? 16 : 128, 1);
  for (int i = 0; i < 2; ++i) agent.Update(batch);  // warm-up: buffers, page faults
  const uint64_t flops0 = nn::FlopCounter::Total();
  for (auto _ : state) {
    agent.Update(batch);
    agent.Update(batch);
  }
  const double flops_per_update = static_cast<double>(nn::FlopCounter::Total() - flops0) / (2.0 * state.iterations());
  state.counters["GFLOP/update"] = flops_per_update * 1e-9;
  state.counters["GFLOP/s"] =
      benchmark::Counter(2.0 * flops_per_update * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Inference(benchmark::State& state, UpdateCase c, bool smoke, nn::Precision precision) {
  auto spec = PaperSpec(c, smoke);
  spec.precision = nn::ChoosePrecision(precision).precision;
  policy::Policy policy(spec);
  policy.Init(1);
  const int uavs = static_cast<int>(state.range(0));
  const learner::sac::Batch batch = testing::RandomBatch(spec, uavs, 1);
  std::mt19937_64 rng(2);
  nn::Mat actions;
  for (auto _ : state) {
    policy.Act(batch.frames, batch.vec, false, &rng, &actions);
    benchmark::DoNotOptimize(actions.data());
  }
}

struct TorchFigures {
  double update_ms = -1;
  std::map<int, double> inference_ms;
};

// Runs the reference for one configuration and reads its RESULT line.
TorchFigures RunTorch(const std::string& script, const UpdateCase& c, int steps, const std::string& env) {
  TorchFigures f;
  const std::string cmd = env + " /usr/bin/python3 " + script + " --imgs " + std::to_string(c.image) + " --stacks " +
                          std::to_string(c.frames) + " --threads 1 --steps " + std::to_string(steps) +
                          " --infer-batches 8 14 2>&1";
  std::fprintf(stderr, "running: %s\n", cmd.c_str());
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return f;
  std::array<char, 8192> line{};
  static const std::regex kAmort(R"(ALL: full=.*? amort=([0-9.]+))");
  static const std::regex kInfer(R"(B(\d+)=([0-9.]+)\()");
  while (std::fgets(line.data(), line.size(), pipe) != nullptr) {
    const std::string text = line.data();
    if (text.rfind("RESULT", 0) != 0) continue;
    std::smatch m;
    if (std::regex_search(text, m, kAmort)) f.update_ms = std::stod(m[1]);
    for (auto it = std::sregex_iterator(text.begin(), text.end(), kInfer); it != std::sregex_iterator(); ++it) {
      f.inference_ms[std::stoi((*it)[1])] = std::stod((*it)[2]);
    }
  }
  const int status = ::pclose(pipe);
  if (status != 0 || f.update_ms < 0) std::fprintf(stderr, "reference run failed (status %d)\n", status);
  return f;
}

std::string Tag(const UpdateCase& c, nn::Precision p) {
  return std::to_string(c.image) + "x" + std::to_string(c.image) + "_stack" + std::to_string(c.frames) +
         (p == nn::Precision::kBf16 ? "_bf16" : "_fp32");
}

// The precisions this CPU runs: float32, and bf16 where it has it.
std::vector<nn::Precision> Precisions() {
  if (nn::bf16::Supported()) return {nn::Precision::kFp32, nn::Precision::kBf16};
  std::printf("%s: bf16 rows left out\n", nn::ChoosePrecision(nn::Precision::kBf16).fallback.c_str());
  return {nn::Precision::kFp32};
}

void RegisterBenchmarks(const std::vector<UpdateCase>& cases, bool smoke, int64_t iterations) {
  const int repetitions = smoke ? 1 : 3;
  benchmark::RegisterBenchmark("sgemm_1024", BM_Sgemm)->Arg(smoke ? 128 : 1024)->Repetitions(repetitions);
  if (nn::bf16::Supported()) {
    benchmark::RegisterBenchmark("gemm_bf16_1024", BM_GemmBf16)->Arg(smoke ? 128 : 1024)->Repetitions(repetitions);
  }
  for (const auto& c : cases) {
    for (const nn::Precision p : Precisions()) {
      for (const bool fused : {false, true}) {
        benchmark::RegisterBenchmark(((fused ? "update_fused_" : "update_") + Tag(c, p)).c_str(), BM_Update, c, smoke,
                                     fused, p)
            ->Iterations(iterations)
            ->Repetitions(repetitions)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
      }
      benchmark::RegisterBenchmark(("inference_" + Tag(c, p)).c_str(), BM_Inference, c, smoke, p)
          ->Arg(8)
          ->Arg(14)
          ->Repetitions(repetitions)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->MinTime(smoke ? 0.01 : 0.5);
    }
  }
}

// One case's lines of the summary: ours in each precision against its GEMM peak (SGEMM, the
// bf16 GEMM), and with --torch-ref against PyTorch, with issue 19's targets for bf16.
void PrintCase(const bench::CapturingReporter& reporter, const UpdateCase& c,
               const std::map<nn::Precision, double>& peak, const std::string& torch, int64_t steps) {
  std::map<nn::Precision, std::array<double, 2>> update_ms;  // [exact, fused]
  std::map<nn::Precision, std::map<int, double>> inference_ms;
  for (const nn::Precision p : Precisions()) {
    const std::string tag = Tag(c, p);
    for (const bool fused : {false, true}) {
      const std::string name = (fused ? "update_fused_" : "update_") + tag + "/";
      update_ms[p][fused] = reporter.Median(name)->time / 2.0;
      const double rate = reporter.MedianCounter(name, "GFLOP/s");
      std::printf("update %s (%s): %.1f ms (amortised), %.1f GFLOP/update, %.1f GFLOP/s = %.0f%% of the %s GEMM\n",
                  tag.c_str(), fused ? "fused encoder update" : "exact SAC-AE", update_ms[p][fused],
                  reporter.MedianCounter(name, "GFLOP/update"), rate, 100.0 * rate / peak.at(p),
                  p == nn::Precision::kBf16 ? "bf16" : "fp32");
    }
    for (int uavs : {8, 14}) {
      inference_ms[p][uavs] = reporter.Median("inference_" + tag + "/" + std::to_string(uavs) + "/")->time;
      std::printf("  inference %d UAVs: %.2f ms\n", uavs, inference_ms[p][uavs]);
    }
  }
  if (torch.empty()) return;
  const std::pair<const char*, const char*> envs[] = {
      {"as installed", ""}, {"malloc tuned", "MALLOC_MMAP_MAX_=0 MALLOC_TRIM_THRESHOLD_=1099511627776"}};
  for (const auto& [label, env] : envs) {
    const TorchFigures t = RunTorch(torch, c, std::max<int64_t>(4, steps), env);
    if (t.update_ms < 0) continue;
    for (const nn::Precision p : Precisions()) {
      const bool bf16 = p == nn::Precision::kBf16;
      std::printf("  PyTorch (%s): update %.1f ms -> ours %s / PyTorch = %.2f exact, %.2f fused", label, t.update_ms,
                  bf16 ? "bf16" : "fp32", update_ms[p][0] / t.update_ms, update_ms[p][1] / t.update_ms);
      for (const auto& [uavs, ms] : t.inference_ms) {
        std::printf("; inference %d UAVs %.2f ms -> %.2f", uavs, ms, inference_ms[p][uavs] / ms);
      }
      std::printf("\n");
      if (!bf16 || std::string(label) != "malloc tuned") continue;
      // Issue 19's targets, against the malloc-tuned PyTorch.
      const auto verdict = [](double ratio, double target) { return ratio <= target ? "met" : "NOT met"; };
      std::printf("  targets (bf16 / malloc-tuned PyTorch): update exact %.2f <= 0.6 %s, fused %.2f <= 0.5 %s",
                  update_ms[p][0] / t.update_ms, verdict(update_ms[p][0] / t.update_ms, 0.6),
                  update_ms[p][1] / t.update_ms, verdict(update_ms[p][1] / t.update_ms, 0.5));
      for (const auto& [uavs, ms] : t.inference_ms) {
        std::printf("; inference %d UAVs %.2f <= 0.7 %s", uavs, inference_ms[p][uavs] / ms,
                    verdict(inference_ms[p][uavs] / ms, 0.7));
      }
      std::printf("\n");
    }
  }
}

// --profile: one network's update (its options; the paper cases' is fused) and 8-UAV
// inference, layer by layer.
void PrintProfile(const policy::PolicySpec& spec, const learner::sac::SacOptions& options, int batch_size,
                  const std::string& tag, bool smoke, int updates) {
  const auto per_update = [&](const std::vector<nn::LayerProfile::Row>& rows, double total_ms, int n) {
    double layers_ms = 0;
    std::printf("| layer | forward, ms | backward, ms | share |\n|---|---|---|---|\n");
    for (const auto& r : rows) {
      const double f = 1e3 * r.seconds[nn::LayerProfile::kForward] / n,
                   b = 1e3 * r.seconds[nn::LayerProfile::kBackward] / n;
      layers_ms += f + b;
      std::printf("| %s | %.2f | %.2f | %.1f %% |\n", r.layer.c_str(), f, b, 100 * (f + b) / total_ms);
    }
    std::printf("| outside the layers | | | %.1f %% |\n\n", 100 * (total_ms - layers_ms) / total_ms);
  };
  learner::sac::SacAgent agent(spec, options, 1);
  const learner::sac::Batch batch = testing::RandomBatch(spec, batch_size, 1);
  for (int i = 0; i < 2; ++i) agent.Update(batch);
  nn::LayerProfile::Take();
  nn::LayerProfile::Enable(true);
  auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < updates; ++i) agent.Update(batch);
  double total_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / updates;
  nn::LayerProfile::Enable(false);
  std::printf("\n### %supdate %s, batch %d: %.1f ms per update (%d updates, actor and targets every %d)\n\n",
              options.fused_encoder_update ? "fused " : "", tag.c_str(), batch_size, total_ms, updates,
              options.actor_update_every);
  per_update(nn::LayerProfile::Take(), total_ms, updates);

  policy::PolicySpec inference = spec;
  inference.precision = nn::ChoosePrecision(options.precision).precision;
  policy::Policy policy(inference);
  policy.Init(1);
  const learner::sac::Batch swarm = testing::RandomBatch(spec, 8, 1);
  std::mt19937_64 rng(2);
  nn::Mat actions;
  const int calls = smoke ? 2 : 200;
  policy.Act(swarm.frames, swarm.vec, false, &rng, &actions);
  nn::LayerProfile::Enable(true);
  start = std::chrono::steady_clock::now();
  for (int i = 0; i < calls; ++i) policy.Act(swarm.frames, swarm.vec, false, &rng, &actions);
  total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / calls;
  nn::LayerProfile::Enable(false);
  std::printf("### inference %s, 8 UAVs: %.2f ms per call\n\n", tag.c_str(), total_ms);
  per_update(nn::LayerProfile::Take(), total_ms, calls);
}

}  // namespace

int main(int argc, char** argv) {
  KeepFreedMemory();  // as every cfsnav process does (common/util/memory.h)
  FlagParser flags("cfsnav-bench-learner", "SAC+RAE+CFS update and inference vs SGEMM and PyTorch.");
  bool torch_ref = false, smoke = false;
  int64_t steps = 10, threads = 1;
  std::string script = "../shared/reference/sac_rae_torch.py";
  flags.AddBool("torch-ref", &torch_ref, "also run the PyTorch reference and print ratios");
  flags.AddString("reference", &script, "path of sac_rae_torch.py");
  flags.AddInt("steps", &steps, {2, 100000}, "timed updates per configuration (even; default 10)");
  flags.AddInt("threads", &threads, {1, 256}, "Eigen threads (default 1)");
  flags.AddBool("smoke", &smoke, "tiny networks, for a quick check that the benchmark runs");
  bool profile = false;
  flags.AddBool("profile", &profile, "print each layer's time instead of benchmarking");
  std::string config_path;
  flags.AddString("config", &config_path,
                  "with --profile: that config's networks, update options and batch size instead of the paper cases");
  bench::SplitArgs args = bench::SplitBenchmarkFlags(argc, argv);
  if (Status s = flags.Parse(args.ours); !s.ok() || flags.help_requested()) {
    std::cerr << (s.ok() ? flags.Usage() : s.message() + "\n");
    return s.ok() ? 0 : 2;
  }
  if (torch_ref && !std::filesystem::exists(script)) {
    std::cerr << "--reference = \"" << script << "\": no such file\n";
    return 2;
  }
  std::optional<config::Config> config;
  if (!config_path.empty()) {
    if (!profile) {
      std::cerr << "--config: only with --profile\n";
      return 2;
    }
    auto loaded = LoadConfigFile(config_path);
    if (!loaded.ok()) {
      std::cerr << loaded.status().message() << "\n";
      return 2;
    }
    config = *loaded;
  }
  nn::SetThreads(static_cast<int>(threads));
  const std::vector<UpdateCase> cases = {{64, 3}, {84, 4}};
  if (profile) {
    for (const nn::Precision p : Precisions()) {
      if (config) {
        learner::sac::SacOptions options = learner::sac::SacOptionsFromConfig(*config);
        options.precision = p;
        PrintProfile(policy::PolicySpecFromConfig(*config), options, config->sac().batch_size(),
                     config_path + (p == nn::Precision::kBf16 ? " bf16" : " fp32"), smoke, static_cast<int>(steps));
        continue;
      }
      for (const auto& c : cases) {
        PrintProfile(PaperSpec(c, smoke), learner::sac::SacOptions{.fused_encoder_update = true, .precision = p},
                     smoke ? 16 : 128, Tag(c, p), smoke, static_cast<int>(steps));
      }
    }
    return 0;
  }
  RegisterBenchmarks(cases, smoke, std::max<int64_t>(1, steps / 2));
  int bench_argc = static_cast<int>(args.theirs.size());
  benchmark::Initialize(&bench_argc, args.theirs.data());
  bench::CapturingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  for (const auto& c : cases) {
    for (const nn::Precision p : Precisions()) {
      for (const char* kind : {"update_", "update_fused_", "inference_"}) {
        if (reporter.Find(kind + Tag(c, p) + "/") == nullptr) return 0;  // filtered: no summary
      }
    }
  }
  std::map<nn::Precision, double> peak = {{nn::Precision::kFp32, reporter.MedianCounter("sgemm", "GFLOP/s")}};
  if (nn::bf16::Supported()) peak[nn::Precision::kBf16] = reporter.MedianCounter("gemm_bf16", "GFLOP/s");
  std::printf("\n== summary (Eigen threads %d; median of the repetitions; single-thread SGEMM this run: %.1f GFLOP/s",
              static_cast<int>(threads), peak[nn::Precision::kFp32]);
  if (peak.contains(nn::Precision::kBf16))
    std::printf(", bf16 GEMM (oneDNN): %.1f GFLOP/s", peak[nn::Precision::kBf16]);
  std::printf(")\n");
  for (const auto& c : cases) PrintCase(reporter, c, peak, torch_ref ? script : "", steps);
  std::printf(
      "(exact: the encoding of s after the critic step is computed once for the actor and RAE losses,\n"
      " the reference computes it for each: same results, less work. fused: sac.fused_encoder_update,\n"
      " one encoder pass for the critic and RAE losses and one Adam step on their summed gradient)\n");
  return 0;
}
