// The standard library's table of Simulink's and bdsim's block names (blocks/foreign_names.cpp):
// every entry names a type the library has, and the names people bring most get the right one.
#include <gtest/gtest.h>

#include "tests/blocks/common_test_support.hpp"

using namespace blockrun;
using namespace blockrun::test;

TEST(ForeignNames, EveryEntryNamesATypeOfTheLibraryOrNone) {
  ASSERT_GT(registry().alias_hints().size(), 100u);
  for (const ForeignName& alias : registry().alias_hints()) {
    EXPECT_TRUE(alias.tool == "Simulink" || alias.tool == "bdsim") << alias.name;
    EXPECT_EQ(registry().find(alias.name), nullptr) << alias.name << " is a type";
    if (alias.type.empty())
      EXPECT_FALSE(alias.note.empty()) << alias.name;
    else
      EXPECT_NE(registry().find(alias.type), nullptr) << alias.name << " -> " << alias.type;
  }
}

TEST(ForeignNames, SimulinksNamesAsItsLibraryShowsThem) {
  EXPECT_EQ(registry().unknown_type_hint("Transfer Fcn"), "Simulink's 'Transfer Fcn' is blockrun's TransferFunction");
  EXPECT_EQ(registry().unknown_type_hint("Discrete-Time Integrator"),
            "Simulink's 'Discrete-Time Integrator' is blockrun's DiscreteIntegrator");
  EXPECT_EQ(registry().unknown_type_hint("Zero-Order Hold"), "Simulink's 'Zero-Order Hold' is blockrun's ZeroOrderHold");
  EXPECT_EQ(registry().unknown_type_hint("From Workspace"), "Simulink's 'From Workspace' is blockrun's FromWorkspace, "
                                                             "inline time + data, a CSV file or a MAT-file");
  EXPECT_EQ(registry().unknown_type_hint("To Workspace"), "Simulink's 'To Workspace' is blockrun's ToWorkspace");
  EXPECT_EQ(registry().unknown_type_hint("State-Space"), "Simulink's 'State-Space' is blockrun's StateSpace");
  EXPECT_EQ(registry().unknown_type_hint("Discrete State-Space"),
            "Simulink's 'Discrete State-Space' is blockrun's DiscreteStateSpace");
  EXPECT_EQ(registry().unknown_type_hint("Rate Limiter"), "Simulink's 'Rate Limiter' is blockrun's RateLimiter");
  EXPECT_EQ(registry().unknown_type_hint("Dead Zone"), "Simulink's 'Dead Zone' is blockrun's DeadZone");
  EXPECT_EQ(registry().unknown_type_hint("Relational Operator"),
            "Simulink's 'Relational Operator' is blockrun's RelationalOperator");
  EXPECT_EQ(registry().unknown_type_hint("Logical Operator"), "Simulink's 'Logical Operator' is blockrun's LogicalOperator");
  EXPECT_NE(registry().unknown_type_hint("MATLAB Function").find("'MATLAB Function' has no equivalent in blockrun: a Fcn"),
            std::string::npos);
  EXPECT_NE(registry().unknown_type_hint("Manual Switch").find("has no equivalent in blockrun: a Switch"),
            std::string::npos);
  EXPECT_EQ(registry().unknown_type_hint("TransferFcn"), registry().unknown_type_hint("Transfer Fcn"));
}

TEST(ForeignNames, BdsimsNamesWithTheirSampledForms) {
  // Before the table, FUNCTION suggested MathFunction and INTEGRATOR_S the continuous Integrator.
  EXPECT_EQ(registry().unknown_type_hint("FUNCTION"),
            "bdsim's FUNCTION is blockrun's Fcn, which evaluates an expression of u1..un, t and $NAMEs, not Python code");
  EXPECT_EQ(registry().unknown_type_hint("INTEGRATOR_S").rfind("bdsim's INTEGRATOR_S is blockrun's DiscreteIntegrator", 0), 0u);
  EXPECT_EQ(registry().unknown_type_hint("INTEGRATOR"), "bdsim's INTEGRATOR is blockrun's Integrator");
  EXPECT_EQ(registry().unknown_type_hint("ZOH"), "bdsim's ZOH is blockrun's ZeroOrderHold");
  EXPECT_EQ(registry().unknown_type_hint("LTI_SS"), "bdsim's LTI_SS is blockrun's StateSpace");
  EXPECT_EQ(registry().unknown_type_hint("LTI_SISO_S"), "bdsim's LTI_SISO_S is blockrun's DiscreteTransferFunction");
  EXPECT_EQ(registry().unknown_type_hint("DERIV_S"), "bdsim's DERIV_S is blockrun's DiscreteDerivative");
  EXPECT_EQ(registry().unknown_type_hint("PIECEWISE").rfind("bdsim's PIECEWISE is blockrun's FromWorkspace", 0), 0u);
  EXPECT_EQ(registry().unknown_type_hint("PROD"), "bdsim's PROD is blockrun's Product");
  EXPECT_EQ(registry().unknown_type_hint("CLIP"), "bdsim's CLIP is blockrun's Saturation");
  EXPECT_EQ(registry().unknown_type_hint("TIME"), "bdsim's TIME is blockrun's Clock");
  EXPECT_NE(registry().unknown_type_hint("DERIV").find("bdsim's DERIV has no equivalent in blockrun"), std::string::npos);
  EXPECT_EQ(registry().unknown_type_hint("FKINE").rfind("bdsim's FKINE is blockrun's DirectKinematics", 0), 0u);
}
