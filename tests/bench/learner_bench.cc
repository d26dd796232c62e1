// cfsnav-bench-learner: the learner's update and the actors' inference, against single-thread
// SGEMM measured in the same run and, with --torch-ref, against PyTorch running the same
// networks and update (../shared/reference/sac_rae_torch.py) in the same invocation.
//
//   build/bin/cfsnav-bench-learner [--torch-ref] [--steps N] [--threads T] [--smoke]
//
// One benchmark iteration of an update case is two updates, one with and one without the actor
// and target step (actor_update_every = target_update_every = 2), so time per iteration / 2 is
// the amortised update, the figure sac_rae_torch.py reports as amortized_ms. FLOPs are counted
// by the layers themselves (nn::FlopCounter), of what the update really computes.
#include <benchmark/benchmark.h>
#include <Eigen/Core>

#include <array>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <regex>
#include <string>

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

void BM_Update(benchmark::State& state, UpdateCase c, bool smoke, bool fused) {
  const auto spec = PaperSpec(c, smoke);
  learner::sac::SacAgent agent(spec, learner::sac::SacOptions{.fused_encoder_update = fused}, 1);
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

void BM_Inference(benchmark::State& state, UpdateCase c, bool smoke) {
  const auto spec = PaperSpec(c, smoke);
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

std::string Tag(const UpdateCase& c) {
  return std::to_string(c.image) + "x" + std::to_string(c.image) + "_stack" + std::to_string(c.frames);
}

void RegisterBenchmarks(const std::vector<UpdateCase>& cases, bool smoke, int64_t iterations) {
  benchmark::RegisterBenchmark("sgemm_1024", BM_Sgemm)
      ->Arg(smoke ? 128 : 1024)
      ->Repetitions(3)
      ->ReportAggregatesOnly(false);
  for (const auto& c : cases) {
    for (const bool fused : {false, true}) {
      benchmark::RegisterBenchmark(((fused ? "update_fused_" : "update_") + Tag(c)).c_str(), BM_Update, c, smoke, fused)
          ->Iterations(iterations)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
    benchmark::RegisterBenchmark(("inference_" + Tag(c)).c_str(), BM_Inference, c, smoke)
        ->Arg(8)
        ->Arg(14)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->MinTime(smoke ? 0.01 : 0.5);
  }
}

// One case's lines of the summary: ours against SGEMM, and with --torch-ref against PyTorch.
void PrintCase(const bench::CapturingReporter& reporter, const UpdateCase& c, double sgemm, const std::string& torch,
               int64_t steps) {
  const std::string tag = Tag(c);
  double update_ms[2] = {0, 0};
  for (const bool fused : {false, true}) {
    const std::string name = (fused ? "update_fused_" : "update_") + tag + "/";
    update_ms[fused] = reporter.Find(name)->time / 2.0;
    const double rate = reporter.Counter(name, "GFLOP/s");
    std::printf("update %s (%s): %.1f ms (amortised), %.1f GFLOP/update, %.1f GFLOP/s = %.0f%% of SGEMM\n", tag.c_str(),
                fused ? "fused encoder update" : "exact SAC-AE", update_ms[fused],
                reporter.Counter(name, "GFLOP/update"), rate, 100.0 * rate / sgemm);
  }
  const auto inference = [&](int uavs) {
    return reporter.Find("inference_" + tag + "/" + std::to_string(uavs) + "/")->time;
  };
  for (int uavs : {8, 14}) std::printf("  inference %d UAVs: %.2f ms\n", uavs, inference(uavs));
  if (torch.empty()) return;
  const std::pair<const char*, const char*> envs[] = {
      {"as installed", ""}, {"malloc tuned", "MALLOC_MMAP_MAX_=0 MALLOC_TRIM_THRESHOLD_=1099511627776"}};
  for (const auto& [label, env] : envs) {
    const TorchFigures t = RunTorch(torch, c, std::max<int64_t>(4, steps), env);
    if (t.update_ms < 0) continue;
    std::printf("  PyTorch (%s): update %.1f ms -> ours / PyTorch = %.2f exact, %.2f fused", label, t.update_ms,
                update_ms[0] / t.update_ms, update_ms[1] / t.update_ms);
    for (const auto& [uavs, ms] : t.inference_ms) {
      std::printf("; inference %d UAVs %.2f ms -> %.2f", uavs, ms, inference(uavs) / ms);
    }
    std::printf("\n");
  }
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
  bench::SplitArgs args = bench::SplitBenchmarkFlags(argc, argv);
  if (Status s = flags.Parse(args.ours); !s.ok() || flags.help_requested()) {
    std::cerr << (s.ok() ? flags.Usage() : s.message() + "\n");
    return s.ok() ? 0 : 2;
  }
  if (torch_ref && !std::filesystem::exists(script)) {
    std::cerr << "--reference = \"" << script << "\": no such file\n";
    return 2;
  }
  nn::SetThreads(static_cast<int>(threads));
  const std::vector<UpdateCase> cases = {{64, 3}, {84, 4}};
  RegisterBenchmarks(cases, smoke, std::max<int64_t>(1, steps / 2));
  int bench_argc = static_cast<int>(args.theirs.size());
  benchmark::Initialize(&bench_argc, args.theirs.data());
  bench::CapturingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  for (const auto& c : cases) {
    for (const char* kind : {"update_", "update_fused_", "inference_"}) {
      if (reporter.Find(kind + Tag(c) + "/") == nullptr) return 0;  // filtered: no summary
    }
  }
  const double sgemm = reporter.Counter("sgemm", "GFLOP/s");
  std::printf("\n== summary (Eigen threads %d; best single-thread SGEMM this run: %.1f GFLOP/s)\n",
              static_cast<int>(threads), sgemm);
  for (const auto& c : cases) PrintCase(reporter, c, sgemm, torch_ref ? script : "", steps);
  std::printf(
      "(exact: the encoding of s after the critic step is computed once for the actor and RAE losses,\n"
      " the reference computes it for each: same results, less work. fused: sac.fused_encoder_update,\n"
      " one encoder pass for the critic and RAE losses and one Adam step on their summed gradient)\n");
  return 0;
}
