// Time per steering inference: fuzzy_walker's engine beside fuzzylite on the same FIS, in the same run.
// fuzzylite (GPL-3) is linked into this benchmark binary only. Prints the ratio at the end.
#include <benchmark/benchmark.h>
#include <fl/Headers.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include "fuzzy_walker/core/control/fuzzy_engine.h"
#include "fuzzy_walker/core/control/user_profile.h"

using namespace fuzzy_walker::core;

namespace {
const FuzzySystem& system5() {
  static FuzzySystem f = [] {
    UserProfile p;
    paperProfile(5, &p);
    return makeSystem(p);
  }();
  return f;
}

const std::vector<std::pair<double, double>>& inputs() {
  static std::vector<std::pair<double, double>> v = [] {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> t(-6, 8), a(18, 42);
    std::vector<std::pair<double, double>> out(1024);
    for (auto& x : out) x = {t(rng), a(rng)};
    return out;
  }();
  return v;
}

void BM_FuzzyWalkerEngine(benchmark::State& state) {
  FuzzyEngine engine;
  engine.configure(system5());
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& in = inputs()[i++ & 1023];
    benchmark::DoNotOptimize(engine.infer(in.first, in.second));
  }
}
BENCHMARK(BM_FuzzyWalkerEngine);

void BM_Fuzzylite(benchmark::State& state) {
  FuzzyEngine exporter;
  exporter.configure(system5());
  std::unique_ptr<fl::Engine> engine(fl::FllImporter().fromString(exporter.toFll(static_cast<int>(state.range(0)))));
  fl::InputVariable* torque = engine->getInputVariable("torque");
  fl::InputVariable* angle = engine->getInputVariable("angle");
  fl::OutputVariable* steering = engine->getOutputVariable("steering");
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& in = inputs()[i++ & 1023];
    torque->setValue(in.first);
    angle->setValue(in.second);
    engine->process();
    benchmark::DoNotOptimize(steering->getValue());
  }
}
BENCHMARK(BM_Fuzzylite)->Arg(100)->Arg(10000);

// The coarsest fuzzylite resolution whose error against resolution 10000 stays within the 0.05 deg/s bound
// on the benchmark inputs: the like-for-like comparison, since this engine's centroid is exact.
int matchedResolution() {
  FuzzyEngine exporter;
  exporter.configure(system5());
  auto outputs = [&](int resolution) {
    std::unique_ptr<fl::Engine> e(fl::FllImporter().fromString(exporter.toFll(resolution)));
    std::vector<double> out;
    for (const auto& in : inputs()) {
      e->getInputVariable("torque")->setValue(in.first);
      e->getInputVariable("angle")->setValue(in.second);
      e->process();
      out.push_back(e->getOutputVariable("steering")->getValue());
    }
    return out;
  };
  const std::vector<double> ref = outputs(10000);
  for (int r = 100; r < 10000; r += 20) {
    const std::vector<double> v = outputs(r);
    double worst = 0;
    for (std::size_t i = 0; i < v.size(); ++i) worst = std::max(worst, std::fabs(v[i] - ref[i]));
    if (worst <= 0.05) return r;
  }
  return 10000;
}

// Keeps each benchmark's time per iteration so the ratio can be printed from this one run.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs)
      if (r.run_type == Run::RT_Iteration) ns_[r.benchmark_name()] = r.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const double ours = ns_["BM_FuzzyWalkerEngine"];
    const double fl100 = ns_["BM_Fuzzylite/100"];
    const double fl10k = ns_["BM_Fuzzylite/10000"];
    double fl_matched = 0;
    std::string matched;
    for (const auto& kv : ns_)
      if (kv.first.rfind("BM_Fuzzylite/", 0) == 0 && kv.first != "BM_Fuzzylite/100" && kv.first != "BM_Fuzzylite/10000") {
        matched = kv.first.substr(13);
        fl_matched = kv.second;
      }
    if (ours > 0) {
      std::printf("\nfuzzy_walker engine (exact centroid): %.3f us per inference\n", ours / 1e3);
      std::printf("fuzzylite resolution 100:   %.3f us  -> ratio %.1fx (target >= 50x)\n", fl100 / 1e3, fl100 / ours);
      if (fl_matched > 0)
        std::printf("fuzzylite resolution %s (coarsest within 0.05 deg/s of resolution 10000): %.3f us  -> ratio %.1fx\n",
                    matched.c_str(), fl_matched / 1e3, fl_matched / ours);
      std::printf("fuzzylite resolution 10000: %.3f us  -> ratio %.1fx\n", fl10k / 1e3, fl10k / ours);
    }
  }

 private:
  std::map<std::string, double> ns_;
};
}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const int matched = matchedResolution();
  if (matched != 100 && matched != 10000) benchmark::RegisterBenchmark("BM_Fuzzylite", BM_Fuzzylite)->Arg(matched);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  return 0;
}
