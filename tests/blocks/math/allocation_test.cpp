// The step loop allocates nothing: every math block's output() runs 1000 times with zero heap
// allocations after its first call. operator new and (on glibc without AddressSanitizer) malloc
// are counted by tests/support/allocation_counter.hpp, included here once for blocks_tests.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <vector>

#include "blocks/library.hpp"
#include "engine/testing/block_harness.hpp"
#include "tests/support/allocation_counter.hpp"

using namespace blockrun;

namespace {
using allocation_counter::count_in;
void escape(void* p) { asm volatile("" : : "g"(p) : "memory"); }

struct Case {
  const char* type;
  Json params;
  std::vector<Size> sizes;
};

// Inputs that keep every block regular: a square input gets 4*I added, so '/' never meets a
// singular matrix.
Eigen::MatrixXd input_for(Size s, int i) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Random(s.rows, s.cols);
  if (s.rows == s.cols) m += 4.0 * Eigen::MatrixXd::Identity(s.rows, s.cols);
  return m.array() + 0.1 * i;
}
}  // namespace

TEST(MathAllocations, TheCounterSeesOperatorNewAndEigen) {
  BLOCKRUN_SKIP_UNLESS_COUNTING_NEW();
  EXPECT_GT(count_in([] {
              auto* v = new std::vector<double>(100);
              escape(v->data());
              delete v;
            }),
            0);
#if BLOCKRUN_COUNTS_MALLOC
  EXPECT_GT(count_in([] {
              Eigen::MatrixXd m(40, 40);
              escape(m.data());
            }),
            0);
#endif
}

TEST(MathAllocations, OutputAllocatesNothingAfterTheFirstCall) {
  const Registry registry = standard_registry();
  const Json matrix = "matrix";
  const std::vector<Case> cases = {
      {"Product", {{"ops", "/*"}, {"multiplication", matrix}}, {{4, 4}, {4, 4}}},
      {"Product", {{"ops", "/*"}, {"multiplication", matrix}}, {{4, 4}, {4, 1}}},
      {"Product", {{"ops", "*/"}, {"multiplication", matrix}}, {{4, 4}, {4, 4}}},
      {"Product", {{"ops", "*/*"}, {"multiplication", matrix}}, {{3, 4}, {4, 4}, {4, 2}}},
      {"Product", {{"ops", "//"}, {"multiplication", matrix}}, {{4, 4}, {4, 4}}},
      {"Product", {{"ops", "/"}, {"multiplication", matrix}}, {{6, 6}}},
      {"Product", {{"ops", "**"}, {"multiplication", matrix}}, {{6, 6}, {6, 6}}},
      {"Product", {{"ops", "*/*"}}, {{3, 1}, {1, 1}, {3, 1}}},
      {"Product", {{"ops", "/"}}, {{3, 1}}},
      {"Sum", {{"signs", "+-+"}}, {{4, 1}, {1, 1}, {4, 1}}},
      {"Sum", {{"signs", "-"}}, {{3, 3}}},
      {"Gain", {{"gain", {{1, 2}, {3, 4}}}, {"multiplication", matrix}}, {{2, 1}}},
      {"Gain", {{"gain", 2.5}}, {{3, 1}}},
      {"Transpose", Json::object(), {{2, 3}}},
      {"Mux", {{"inputs", 3}}, {{2, 1}, {1, 1}, {3, 1}}},
      {"Demux", {{"outputs", {1, 3}}}, {{4, 1}}},
      {"Selector", {{"indices", {3, 1}}}, {{3, 1}}},
      {"Saturation", {{"lower", {0, "-inf", -1}}, {"upper", 0.5}}, {{3, 1}}},
      {"MathFunction", {{"function", "sin"}}, {{3, 2}}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(c.type) + " " + c.params.dump());
    BlockHarness h(registry, c.type, c.params, c.sizes);
    for (std::size_t i = 0; i < c.sizes.size(); ++i) h.set_input(static_cast<int>(i), input_for(c.sizes[i], static_cast<int>(i)));
    Block& block = h.block();
    block.output(Step{0, 0.0});
    const Eigen::MatrixXd first = h.out(0);
    const long n = count_in([&] {
      for (long k = 1; k <= 1000; ++k) block.output(Step{k, k * 0.001});
    });
    EXPECT_EQ(n, 0);
    EXPECT_EQ(h.out(0), first);  // the same inputs give the same outputs, call after call
  }
}

TEST(MathAllocations, MatrixProductResultIsRightAfterTheCountedCalls) {
  const Registry registry = standard_registry();
  BlockHarness h(registry, "Product", {{"ops", "/*"}, {"multiplication", "matrix"}}, {{4, 4}, {4, 4}});
  const Eigen::MatrixXd a = input_for({4, 4}, 0);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(4, 4);
  h.set_input(0, a);
  h.set_input(1, b);
  h.block().output(Step{0, 0.0});
  EXPECT_EQ(count_in([&] {
              for (long k = 1; k <= 1000; ++k) h.block().output(Step{k, k * 0.001});
            }),
            0);
  const Eigen::MatrixXd expected = a.partialPivLu().solve(b);
  EXPECT_LT((h.out(0) - expected).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((a * h.out(0) - b).cwiseAbs().maxCoeff(), 1e-13);
}

// the common blocks' (docs/diagram-format.md#48-simulinks-common-blocks) blocks: output() and update(), the whole step of a block with state, 1000 times
// with zero allocations after the first step (the ring buffers and Fcn's bytecode are built
// before the run).
TEST(CommonBlockAllocations, AStepAllocatesNothingAfterTheFirst) {
  const Registry registry = standard_registry();
  const std::vector<Case> cases = {
      {"Ground", {{"size", {3, 2}}}, {}},
      {"Terminator", Json::object(), {{3, 1}}},
      {"Switch", {{"criterion", "u2 > threshold"}}, {{3, 1}, {1, 1}, {3, 1}}},
      {"RelationalOperator", {{"operator", ">="}}, {{4, 1}, {1, 1}}},
      {"LogicalOperator", {{"operator", "XOR"}, {"inputs", 3}}, {{3, 1}, {3, 1}, {1, 1}}},
      {"LogicalOperator", {{"operator", "OR"}, {"inputs", 1}}, {{3, 2}}},
      {"LogicalOperator", {{"operator", "NOT"}}, {{2, 1}}},
      {"MinMax", {{"function", "max"}, {"inputs", 2}}, {{3, 1}, {1, 1}}},
      {"MinMax", Json::object(), {{2, 3}}},
      {"DeadZone", Json::object(), {{4, 1}}},
      {"Quantizer", {{"interval", 0.1}}, {{4, 1}}},
      {"RateLimiter", {{"rising", 0.5}}, {{3, 1}}},
      {"Relay", {{"on_point", 0.2}, {"off_point", -0.2}}, {{3, 1}}},
      {"Lookup1D", {{"breakpoints", {-1, 0, 0.5, 1}}, {"table", {0, 1, 4, 9}}}, {{5, 1}}},
      {"Lookup1D", {{"breakpoints", {-1, 1}}, {"table", {0, 1}}, {"interpolation", "nearest"}}, {{5, 1}}},
      {"Lookup2D", {{"row_breakpoints", {-1, 1}}, {"col_breakpoints", {-1, 0, 1}}, {"table", {{1, 2, 3}, {4, 5, 6}}}},
       {{3, 1}, {3, 1}}},
      {"Fcn", {{"expression", "u1*sin(t) + atan2(u2, 1) + round(u3) + (u1 > u2)"}}, {{3, 1}}},
      {"Fcn", {{"expressions", {"u1", "max(u1, u2)^2", "floor(u2) - ceil(u1)"}}}, {{2, 1}}},
      {"Delay", {{"length", 7}}, {{3, 1}}},
      {"TransportDelay", {{"delay", 2.5}}, {{3, 1}}},
      {"PID", {{"P", 2}, {"I", 1}, {"D", 0.1}, {"N", 1}, {"lower", -1}, {"upper", 1}}, {{2, 1}}},
      {"PulseGenerator", {{"period", 0.3}}, {}},
      {"SignalGenerator", {{"waveform", "square"}}, {}},
      // The discrete blocks and random sources (the state-space update swaps two
      // preallocated vectors; the transfer function shifts its history).
      {"DiscreteStateSpace",
       {{"A", {{0.5, 0.1, 0}, {0, 0.5, 0.1}, {0, 0, 0.5}}}, {"B", {{1, 0}, {0, 1}, {1, 1}}}, {"C", {{1, 0, 1}, {0, 1, 0}}},
        {"D", {{0, 1}, {1, 0}}}, {"initial", 1}},
       {{2, 1}}},
      {"DiscreteStateSpace", {{"A", {{0.9, 0.1}, {0, 0.9}}}, {"B", {0, 1}}, {"C", {{1, 0}}}}, {{1, 1}}},
      {"DiscreteTransferFunction", {{"numerator", {1, 0.5, 0.25}}, {"denominator", {1, -0.5, 0.1}}}, {{1, 1}}},
      {"DiscreteTransferFunction", {{"numerator", 1}, {"denominator", {1, -0.9}}}, {{1, 1}}},
      {"ZeroOrderHold", Json::object(), {{3, 2}}},
      {"RandomNumber", {{"mean", {0, 1, 2}}, {"std", 2}}, {}},
      {"UniformRandomNumber", {{"min", -1}, {"max", {1, 2, 3, 4}}}, {}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(c.type) + " " + c.params.dump());
    BlockHarness h(registry, c.type, c.params, c.sizes);
    for (std::size_t i = 0; i < c.sizes.size(); ++i) h.set_input(static_cast<int>(i), input_for(c.sizes[i], static_cast<int>(i)));
    Block& block = h.block();
    const bool outputs = block.output_count() > 0;
    if (outputs) block.output(Step{0, 0.0});
    block.update(Step{0, 0.0});
    const long n = count_in([&] {
      for (long k = 1; k <= 1000; ++k) {
        const Step step{k, k * 0.001};
        if (outputs) block.output(step);
        block.update(step);
      }
    });
    EXPECT_EQ(n, 0);
  }
}
