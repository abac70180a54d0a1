// RandomNumber and UniformRandomNumber: the counter-based generator against published test
// vectors and golden values from an independent transcription of docs/semantics.md, the streams'
// independence from the rest of the diagram, and their statistics with fixed seeds (deterministic,
// so these checks cannot flake: they pass or fail the same way on every run).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "blocks/library.hpp"
#include "blocks/sources/counter_random.hpp"
#include "engine/testing/block_harness.hpp"
#include "tests/engine/engine_helpers.hpp"

using namespace blockrun;
using namespace blockrun::testing;
namespace cr = blockrun::blocks::counter_random;

namespace {

// `count` draws of the block's first output element (or element `e`), hit after hit.
std::vector<double> draws(const std::string& type, const Json& params, long count, Eigen::Index e = 0) {
  BlockHarness h(standard_registry(), type, params, {});
  std::vector<double> v;
  v.reserve(static_cast<std::size_t>(count));
  for (long j = 0; j < count; ++j) v.push_back(h.step()(e, 0));
  return v;
}

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}
double std_of(const std::vector<double>& v) {
  const double m = mean_of(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double ma = mean_of(a), mb = mean_of(b);
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}
// sqrt(n) * the Kolmogorov-Smirnov distance of the sample from `cdf`.
template <class Cdf>
double ks_statistic(std::vector<double> v, Cdf cdf) {
  std::sort(v.begin(), v.end());
  const double n = static_cast<double>(v.size());
  double d = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double f = cdf(v[i]);
    d = std::max({d, static_cast<double>(i + 1) / n - f, f - static_cast<double>(i) / n});
  }
  return d * std::sqrt(n);
}

std::string random_diagram(const std::string& extra_blocks, const std::string& extra_links,
                           const std::string& simulation = R"({"dt": 0.1, "t_final": 2})") {
  return diagram(R"({"name": "noise", "type": "RandomNumber", "params": {"mean": [0, 10], "std": [1, 2], "seed": 4}},
                    {"name": "log", "type": "ToWorkspace"})" + extra_blocks,
                 R"({"from": "noise", "to": "log"})" + extra_links, simulation);
}

Eigen::MatrixXd run_log(const std::string& text, const std::string& log = "log", const CompileOptions& options = {}) {
  Simulator sim(compile_text(text, options));
  const RunResult r = sim.run();
  EXPECT_TRUE(r.completed);
  return sim.log(log);
}

}  // namespace

TEST(CounterRandom, SplitMixAndFnvMatchTheirPublishedTestVectors) {
  // SplitMix64 seeded with 1234567 (Vigna's splitmix64.c): its first two outputs.
  EXPECT_EQ(cr::split(1234567), 6457827717110365317ULL);
  EXPECT_EQ(cr::split(1234567 + 0x9e3779b97f4a7c15ULL), 3203168211198807973ULL);
  // FNV-1a 64 of "" and "a" (the FNV reference's test vectors).
  EXPECT_EQ(cr::fnv1a(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(cr::fnv1a("a"), 0xaf63dc4c8601ec8cULL);
}

TEST(CounterRandom, StreamsEqualTheGoldenValuesOfTheDocumentedAlgorithm) {
  // Computed by a Python transcription of docs/semantics.md ("Random sources"), not by this code:
  // if these change, every saved random run changes with them.
  const std::uint64_t k0 = cr::key(0, 0, "noise");
  EXPECT_EQ(k0, 0xafc485a55ed2fcd3ULL);
  EXPECT_EQ(cr::unit(k0, 0, 0), 0x1.6cc868f33cb63p-1);
  EXPECT_EQ(cr::unit(k0, 0, 1), 0x1.a887950e0a674p-3);
  EXPECT_EQ(cr::unit(k0, 1, 0), 0x1.bc4443c2605cep-2);
  EXPECT_EQ(cr::unit(k0, 2, 1), 0x1.9e63484dc2ed6p-2);
  // Normal draws go through libm's log and cos: equal to rounding on another libm.
  EXPECT_NEAR(cr::normal(k0, 0, 0), 0x1.acadd3155bbf6p-2, 1e-15);
  EXPECT_NEAR(cr::normal(k0, 0, 1), 0x1.f2412902cd1f1p-1, 1e-15);
  EXPECT_NEAR(cr::normal(k0, 2, 0), -0x1.61959cfd7652fp+0, 2e-15);
  const std::uint64_t k1 = cr::key(7, 3, "sub/noise");
  EXPECT_EQ(k1, 0xf6e960b39ed56878ULL);
  EXPECT_EQ(cr::unit(k1, 0, 0), 0x1.c57a755622d20p-6);
  EXPECT_EQ(cr::unit(k1, 1, 1), 0x1.56b38eccbc9f8p-3);
  EXPECT_NEAR(cr::normal(k1, 1, 1), -0x1.5f7908d5ce64fp+0, 2e-15);

  // The blocks draw exactly these: element e of hit j (the harness's path is "test", seed 0).
  const std::uint64_t kt = cr::key(0, 5, "test");
  BlockHarness u(standard_registry(), "UniformRandomNumber", {{"min", {-1, 2}}, {"max", {1, 6}}, {"seed", 5}}, {});
  BlockHarness n(standard_registry(), "RandomNumber", {{"mean", {1, -2}}, {"std", {2, 0.5}}, {"seed", 5}}, {});
  for (std::uint64_t j = 0; j < 5; ++j) {
    const Eigen::MatrixXd yu = u.step(), yn = n.step();
    EXPECT_EQ(yu(0, 0), -1 + 2 * cr::unit(kt, j, 0));
    EXPECT_EQ(yu(1, 0), 2 + 4 * cr::unit(kt, j, 1));
    EXPECT_EQ(yn(0, 0), 1 + 2 * cr::normal(kt, j, 0));
    EXPECT_EQ(yn(1, 0), -2 + 0.5 * cr::normal(kt, j, 1));
  }
}

TEST(CounterRandom, UniformNeverReachesItsUpperBound) {
  // unit < 1 always, but lo + (hi - lo)*unit may round up to hi: it is kept below.
  const std::uint64_t k = cr::key(0, 0, "x");
  for (std::uint64_t j = 0; j < 10000; ++j) {
    const double y = cr::uniform(k, j, 0, 1.0, std::nextafter(1.0, 2.0));
    EXPECT_GE(y, 1.0);
    EXPECT_LT(y, std::nextafter(1.0, 2.0));
  }
}

TEST(RandomNumber, IsADiscreteSourceHeldBetweenHits) {
  BlockHarness h(standard_registry(), "RandomNumber", Json::object(), {});
  EXPECT_TRUE(h.block().has_state());
  EXPECT_EQ(h.output_size(), (Size{1, 1}));
  // sample_time 0.3 at dt 0.1: a new draw at k = 0, 3, 6 (hits j = 0, 1, 2), held between.
  const Eigen::MatrixXd m = run_log(diagram(
      R"({"name": "n", "type": "RandomNumber", "sample_time": 0.3}, {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "n", "to": "log"})", R"({"dt": 0.1, "t_final": 0.8})"));
  ASSERT_EQ(m.rows(), 9);
  const std::uint64_t k = cr::key(0, 0, "n");
  for (int step = 0; step < 9; ++step) EXPECT_EQ(m(step, 1), cr::normal(k, static_cast<std::uint64_t>(step / 3), 0)) << step;
}

TEST(RandomNumber, ShowsHitZerosDrawBeforeItsFirstHit) {
  // [0.3, 0.2]: hits at k = 2, 5; before k = 2 the output is its initial state, hit 0's draw.
  const Eigen::MatrixXd m = run_log(diagram(
      R"({"name": "n", "type": "UniformRandomNumber", "sample_time": [0.3, 0.2]}, {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "n", "to": "log"})", R"({"dt": 0.1, "t_final": 0.6})"));
  const std::uint64_t k = cr::key(0, 0, "n");
  const double expected[] = {cr::unit(k, 0, 0), cr::unit(k, 0, 0), cr::unit(k, 0, 0), cr::unit(k, 0, 0),
                             cr::unit(k, 0, 0), cr::unit(k, 1, 0), cr::unit(k, 1, 0)};
  ASSERT_EQ(m.rows(), 7);
  for (int step = 0; step < 7; ++step) EXPECT_EQ(m(step, 1), expected[step]) << step;
}

TEST(RandomNumber, ARerunIsBitIdentical) {
  const std::string text = random_diagram("", "");
  Simulator sim(compile_text(text));
  ASSERT_TRUE(sim.run().completed);
  const Eigen::MatrixXd first = sim.log("log");
  ASSERT_TRUE(sim.run().completed);  // the same Simulator again
  EXPECT_TRUE(sim.log("log") == first);
  EXPECT_TRUE(run_log(text) == first);  // a fresh compile
  EXPECT_NE(first(0, 1), first(1, 1));  // it does draw
}

TEST(RandomNumber, AStreamDoesNotChangeWhenTheDiagramAroundItDoes) {
  const Eigen::MatrixXd alone = run_log(random_diagram("", ""));
  // Another random block before it (same block seed), a Gain on it, and another log: the
  // execution order and everything around 'noise' change, its draws do not.
  const Eigen::MatrixXd crowded = run_log(diagram(
      R"({"name": "other", "type": "UniformRandomNumber", "params": {"seed": 4}},
         {"name": "other2", "type": "RandomNumber", "params": {"mean": [0, 10], "std": [1, 2], "seed": 4}},
         {"name": "g", "type": "Gain", "params": {"gain": 3}},
         {"name": "olog", "type": "ToWorkspace"},
         {"name": "noise", "type": "RandomNumber", "params": {"mean": [0, 10], "std": [1, 2], "seed": 4}},
         {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "other", "to": "g"}, {"from": "g", "to": "olog"}, {"from": "noise", "to": "log"})",
      R"({"dt": 0.1, "t_final": 2})"));
  EXPECT_TRUE(crowded == alone);
}

TEST(RandomNumber, TwoBlocksWithTheSameSeedButDifferentPathsDiffer) {
  const std::string text = diagram(
      R"({"name": "a", "type": "RandomNumber", "params": {"seed": 1}}, {"name": "b", "type": "RandomNumber", "params": {"seed": 1}},
         {"name": "s", "type": "Subsystem", "params": {"diagram": {"blocks": [
             {"name": "a", "type": "RandomNumber", "params": {"seed": 1}}, {"name": "out", "type": "Outport"}],
             "links": [{"from": "a", "to": "out"}]}}},
         {"name": "la", "type": "ToWorkspace"}, {"name": "lb", "type": "ToWorkspace"}, {"name": "ls", "type": "ToWorkspace"})",
      R"({"from": "a", "to": "la"}, {"from": "b", "to": "lb"}, {"from": "s", "to": "ls"})", R"({"dt": 0.001, "t_final": 10})");
  Simulator sim(compile_text(text));
  ASSERT_TRUE(sim.run().completed);
  std::vector<double> a, b, s;
  for (const auto& [name, v] : {std::pair{"la", &a}, std::pair{"lb", &b}, std::pair{"ls", &s}}) {
    const Eigen::MatrixXd m = sim.log(name);
    for (Eigen::Index i = 0; i < m.rows(); ++i) v->push_back(m(i, 1));
  }
  ASSERT_EQ(a.size(), 10001u);
  EXPECT_EQ(a[0], cr::normal(cr::key(0, 1, "a"), 0, 0));
  EXPECT_EQ(s[0], cr::normal(cr::key(0, 1, "s/a"), 0, 0));  // the path inside the subsystem
  // Independent: no equal draws, and correlations within 4 sigma (1/sqrt(n)) of 0.
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_NE(a[i], b[i]) << i;
    ASSERT_NE(a[i], s[i]) << i;
  }
  const double bound = 4 / std::sqrt(static_cast<double>(a.size()));
  EXPECT_LT(std::abs(correlation(a, b)), bound);
  EXPECT_LT(std::abs(correlation(a, s)), bound);
  EXPECT_LT(std::abs(correlation(b, s)), bound);
}

TEST(RandomNumber, TheRunsSeedComesFromTheDiagramOrTheCompileOptions) {
  const std::string zero = random_diagram("", "");
  const std::string five = random_diagram("", "", R"({"dt": 0.1, "t_final": 2, "seed": 5})");
  const Eigen::MatrixXd m0 = run_log(zero), m5 = run_log(five);
  EXPECT_NE(m0(0, 1), m5(0, 1));
  CompileOptions seed5;
  seed5.seed = 5;
  EXPECT_TRUE(run_log(zero, "log", seed5) == m5);  // --seed 5 is simulation.seed 5
  CompileOptions seed0;
  seed0.seed = 0;
  EXPECT_TRUE(run_log(five, "log", seed0) == m0);  // and overrides it
  const std::uint64_t k = cr::key(5, 4, "noise");
  EXPECT_EQ(m5(3, 2), 10 + 2 * cr::normal(k, 3, 1));
}

TEST(RandomNumber, ElementsOfAVectorAreIndependent) {
  const auto a = draws("RandomNumber", {{"mean", {0, 0}}}, 100000, 0);
  const auto b = draws("RandomNumber", {{"mean", {0, 0}}}, 100000, 1);
  EXPECT_LT(std::abs(correlation(a, b)), 4 / std::sqrt(1e5));
  // and successive draws too (lag 1)
  const std::vector<double> head(a.begin(), a.end() - 1), tail(a.begin() + 1, a.end());
  EXPECT_LT(std::abs(correlation(head, tail)), 4 / std::sqrt(1e5));
}

TEST(RandomNumber, MeanAndStdOf100kDrawsAreWithin4SigmaOfTheTargets) {
  const double n = 1e5;
  const auto v = draws("RandomNumber", {{"mean", 2.5}, {"std", 3}, {"seed", 11}}, 100000);
  EXPECT_NEAR(mean_of(v), 2.5, 4 * 3 / std::sqrt(n));
  EXPECT_NEAR(std_of(v), 3.0, 4 * 3 / std::sqrt(2 * n));
  // std 0: the mean exactly
  for (double x : draws("RandomNumber", {{"mean", -1}, {"std", 0}}, 10)) EXPECT_EQ(x, -1);
}

TEST(RandomNumber, DrawsPassAKolmogorovSmirnovTestAgainstTheNormalCdf) {
  const auto v = draws("RandomNumber", {{"seed", 2}}, 100000);
  // sqrt(n)*D above 1.95 has probability 0.001 for a normal sample; the seed is fixed.
  EXPECT_LT(ks_statistic(v, [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }), 1.95);
}

TEST(UniformRandomNumber, MeanAndStdOf100kDrawsAreWithin4SigmaOfTheTargets) {
  const double n = 1e5, sd = 4 / std::sqrt(12.0);
  const auto v = draws("UniformRandomNumber", {{"min", -1}, {"max", 3}, {"seed", 11}}, 100000);
  EXPECT_NEAR(mean_of(v), 1.0, 4 * sd / std::sqrt(n));
  // the sample std's own std for a uniform: sd * sqrt((kurtosis - 1)/(4n)), kurtosis 9/5
  EXPECT_NEAR(std_of(v), sd, 4 * sd * std::sqrt(0.8 / (4 * n)));
  for (double x : v) {
    ASSERT_GE(x, -1);
    ASSERT_LT(x, 3);
  }
}

TEST(UniformRandomNumber, ChiSquareAndKolmogorovSmirnovAcceptUniformity) {
  const auto v = draws("UniformRandomNumber", {{"seed", 3}}, 100000);
  std::vector<double> bins(100, 0.0);
  for (double x : v) bins[static_cast<std::size_t>(x * 100)] += 1;
  double chi2 = 0;
  for (double o : bins) chi2 += (o - 1000) * (o - 1000) / 1000;
  // 99 degrees of freedom: mean 99, std sqrt(198) = 14.1; 4 sigma above is 155.
  EXPECT_LT(chi2, 155);
  EXPECT_GT(chi2, 43);  // and not suspiciously even either (4 sigma below)
  EXPECT_LT(ks_statistic(v, [](double x) { return x; }), 1.95);
}

TEST(RandomSources, BadParametersAreRefusedAtTheParameter) {
  const Registry registry = standard_registry();
  auto message = [&](const std::string& type, const Json& params) {
    try {
      BlockHarness h(registry, type, params, {});
    } catch (const Error& e) {
      return e.where().parameter + ": " + e.message();
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("RandomNumber", {{"std", -2}}).find("std: "), std::string::npos);
  EXPECT_NE(message("RandomNumber", {{"std", -2}}).find("must be >= 0, found -2"), std::string::npos);
  EXPECT_NE(message("RandomNumber", {{"std", {1, -1}}}).find("element 2"), std::string::npos);
  EXPECT_NE(message("RandomNumber", {{"seed", -3}}).find("seed: "), std::string::npos);
  EXPECT_NE(message("RandomNumber", {{"seed", 1.5}}).find("whole number"), std::string::npos);
  EXPECT_NE(message("RandomNumber", {{"mean", {1, 2, 3}}, {"std", {1, 2}}}).find("3 elements"), std::string::npos);
  EXPECT_NE(message("UniformRandomNumber", {{"min", 2}, {"max", 2}}).find("max: "), std::string::npos);
  EXPECT_NE(message("UniformRandomNumber", {{"min", 2}, {"max", 1}}).find("min = 2 and max = 1"), std::string::npos);
  EXPECT_NE(message("UniformRandomNumber", {{"min", -1e308}, {"max", 1e308}}).find("overflows"), std::string::npos);
  EXPECT_NE(message("UniformRandomNumber", {{"seed", -1}}).find("seed: "), std::string::npos);
  EXPECT_EQ(message("UniformRandomNumber", {{"min", {0, 5}}, {"max", 10}}), "accepted");
}
