// A block's params resolved where the loader keeps them (its diagram's document, read in place)
// and from the same params as JSON (a model built by hand): the values by hand, then both paths
// alike, bit for bit, place for place, and refusal for refusal.
#include <gtest/gtest.h>

#include "engine/compile/resolve.hpp"
#include "engine/load/json_source.hpp"
#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

// What one path made of a block's params: its Params, or its refusal ("file:line:col: ...").
struct Outcome {
  std::optional<Params> params;
  std::string refusal;
};

class BothPaths {
 public:
  // `block` is one block object, as a diagram writes it: {"name": ..., "type": ..., "params": ...}.
  explicit BothPaths(const std::string& block) : doc_(parse_json_text(block, "d.json")) {
    scope_.declare("K", 3, {});
    scope_.declare("name", "log", {});
    context_.scope = &scope_;
    context_.block_node = 0;
    context_.position = [doc = doc_.get()](std::uint32_t block_node, const std::string& param) {
      const std::uint32_t node = doc->descendant(block_node, {"params", param});
      return node == JsonDocument::kNoNode ? std::pair<int, int>{0, 0} : doc->position(node);
    };
    info_ = test_registry().find(std::string(doc_->string(*doc_->child(0, "type"))));
  }

  Outcome in_place() const {
    return outcome([&] {
      return resolve_params(*info_, *doc_, doc_->descendant(0, {"params"}), "b", doc_->where_of(0), context_);
    });
  }
  Outcome as_json() const {
    return outcome([&] {
      return resolve_params(*info_, doc_->json(doc_->descendant(0, {"params"})), "b", doc_->where_of(0), context_);
    });
  }

  // Both paths give the same values (bit for bit, given or defaulted), at the same places, or the
  // same refusal at the same place.
  void expect_alike() const {
    const Outcome a = in_place();
    const Outcome b = as_json();
    ASSERT_EQ(a.params.has_value(), b.params.has_value()) << a.refusal << " | " << b.refusal;
    EXPECT_EQ(a.refusal, b.refusal);
    if (!a.params) return;
    EXPECT_TRUE(a.params->same_values(*b.params));
    EXPECT_EQ(a.params->to_json(), b.params->to_json());
    for (const ParamSpec& spec : info_->params)
      EXPECT_EQ(a.params->error(spec.name, "").where().str(), b.params->error(spec.name, "").where().str()) << spec.name;
  }

 private:
  template <class F>
  static Outcome outcome(F resolve) {
    try {
      return {resolve(), ""};
    } catch (const Error& e) {
      return {std::nullopt, e.where().str() + ": " + e.message() + " [" + e.hint() + "]"};
    }
  }

  std::shared_ptr<const JsonDocument> doc_;
  ParameterScope scope_;
  ResolveContext context_;
  const BlockInfo* info_ = nullptr;
};

TEST(ResolveInPlace, TheUsualValuesAreReadAsWritten) {
  {
    const BothPaths gain(R"({"name": "b", "type": "Gain", "params": {"gain": 2.5, "multiplication": "matrix"}})");
    const Params p = *gain.in_place().params;
    EXPECT_EQ(p.number("gain"), 2.5);
    EXPECT_EQ(p.string("multiplication"), "matrix");
    EXPECT_TRUE(p.given("gain"));
    EXPECT_EQ(p.error("gain", "").where().str(), "d.json:1:48: block 'b' (Gain): parameter 'gain': ");
  }
  {
    const BothPaths vector(R"({"name": "b", "type": "Gain", "params": {"gain": [1, -2, 3e-3]}})");
    const Params p = *vector.in_place().params;
    ASSERT_EQ(p.matrix("gain").rows(), 3);
    ASSERT_EQ(p.matrix("gain").cols(), 1);
    EXPECT_EQ(p.matrix("gain")(1, 0), -2.0);
    EXPECT_EQ(p.matrix("gain")(2, 0), 0.003);
    EXPECT_EQ(p.string("multiplication"), "elementwise");  // the default
    EXPECT_FALSE(p.given("multiplication"));
  }
  {
    const BothPaths big(R"({"name": "b", "type": "Constant", "params": {"value": 18446744073709551615}})");
    EXPECT_EQ(big.in_place().params->number("value"), 18446744073709551615.0);
  }
  {
    const BothPaths mux(R"({"name": "b", "type": "Mux", "params": {"inputs": 3.0}})");
    EXPECT_EQ(mux.in_place().params->integer("inputs"), 3);
  }
  {
    const BothPaths integrator(R"({"name": "b", "type": "Integrator", "params": {"state_port": true}})");
    EXPECT_TRUE(integrator.in_place().params->boolean("state_port"));
  }
  {
    const BothPaths reference(R"({"name": "b", "type": "Gain", "params": {"gain": "$K"}})");
    EXPECT_EQ(reference.in_place().params->number("gain"), 3.0);
    const BothPaths expression(R"({"name": "b", "type": "Gain", "params": {"gain": [1, "2 * $K"]}})");
    EXPECT_EQ(expression.in_place().params->matrix("gain")(1, 0), 6.0);
  }
}

TEST(ResolveInPlace, EveryKindOfValueResolvesAsFromItsJson) {
  for (const char* block : {
           R"({"name": "b", "type": "Gain", "params": {"gain": 2.5, "multiplication": "matrix_right"}})",
           R"({"name": "b", "type": "Gain", "params": {"gain": -4}})",
           R"({"name": "b", "type": "Gain", "params": {"gain": [1, -2, 3e-3]}})",
           R"({"name": "b", "type": "Gain", "params": {"gain": [[1, 2], [3, 4]]}})",
           R"({"name": "b", "type": "Gain", "params": {"gain": "$K"}})",
           R"({"name": "b", "type": "Gain", "params": {"gain": "2 * $K"}})",
           R"({"name": "b", "type": "Gain", "params": {"gain": [1, "$K"]}})",
           R"({"name": "b", "type": "Gain"})",
           R"({"name": "b", "type": "Gain", "params": null})",
           R"({"name": "b", "type": "Gain", "params": {}})",
           R"({"name": "b", "type": "Constant", "params": {"value": 18446744073709551615}})",
           R"({"name": "b", "type": "Constant", "params": {"value": -9223372036854775808}})",
           R"({"name": "b", "type": "Mux", "params": {"inputs": 3}})",
           R"({"name": "b", "type": "Mux", "params": {"inputs": 2.0}})",
           R"({"name": "b", "type": "Mux", "params": {"inputs": "$K"}})",
           R"({"name": "b", "type": "Sum", "params": {"signs": "+-+"}})",
           R"({"name": "b", "type": "Integrator", "params": {"state_port": true, "reset": "rising"}})",
           R"({"name": "b", "type": "Fcn", "params": {"expression": "u1 * $K"}})",
           R"({"name": "b", "type": "Fcn", "params": {"expressions": ["u1", "$K * u2"]}})",
           R"({"name": "b", "type": "ToWorkspace", "params": {"labels": "$name", "decimation": 2}})",
           R"({"name": "b", "type": "ToWorkspace", "params": {"labels": ["x", "y"], "format": "mat"}})",
           R"({"name": "b", "type": "Fcn", "params": {}})",
       }) {
    SCOPED_TRACE(block);
    BothPaths(block).expect_alike();
  }
}

TEST(ResolveInPlace, EveryRefusalIsTheJsonPathsWithItsPlace) {
  for (const char* block : {
           R"({"name": "b", "type": "Gain", "params": {"gian": 1}})",
           R"({"name": "b", "type": "Gain", "params": {"gain": true}})",
           R"({"name": "b", "type": "Gain", "params": {"gain": []}})",
           R"({"name": "b", "type": "Gain", "params": {"gain": {"k": 1}}})",
           R"({"name": "b", "type": "Gain", "params": {"gain": [1, "x"]}})",
           R"({"name": "b", "type": "Gain", "params": {"gain": [[1, 2], [3]]}})",
           R"({"name": "b", "type": "Gain", "params": {"gain": [1, [2]]}})",
           R"({"name": "b", "type": "Gain", "params": {"gain": "$L"}})",
           R"({"name": "b", "type": "Gain", "params": {"multiplication": "matrx"}})",
           R"({"name": "b", "type": "Gain", "params": {"multiplication": 2}})",
           R"({"name": "b", "type": "Gain", "params": [1]})",
           R"({"name": "b", "type": "Gain", "params": "gain"})",
           R"({"name": "b", "type": "Mux", "params": {"inputs": 2.5}})",
           R"({"name": "b", "type": "Mux", "params": {"inputs": true}})",
           R"({"name": "b", "type": "Sum", "params": {"signs": 2}})",
           R"({"name": "b", "type": "Integrator", "params": {"state_port": 1}})",
           R"({"name": "b", "type": "Fcn", "params": {"expressions": ["u1", 2]}})",
       }) {
    SCOPED_TRACE(block);
    const BothPaths both(block);
    EXPECT_FALSE(both.in_place().params);
    both.expect_alike();
  }
}

}  // namespace
}  // namespace blockrun::testing
