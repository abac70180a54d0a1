// The solver table (engine/solvers/solver.hpp): one row per solver, and the users' docs list the
// same solvers in the same order (docs/diagram-format.md#the-solvers).
#include <fstream>
#include <regex>
#include <sstream>

#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

TEST(SolverTable, EveryNameIsFoundAndEveryIntegratingSolverIsMade) {
  for (const std::string& name : solver_names()) {
    const SolverKind* kind = find_solver(name);
    ASSERT_NE(kind, nullptr) << name;
    SolverOptions options;
    options.name = name;
    const bool integrates = kind->step == SolverKind::Step::Fixed || kind->step == SolverKind::Step::Variable;
    EXPECT_EQ(make_solver(options) != nullptr, integrates) << name;
  }
  EXPECT_EQ(find_solver("ode54"), nullptr);
  EXPECT_EQ(solver_names(SolverKind::Step::Fixed), "ode1, ode2, ode4");
  EXPECT_EQ(solver_names(SolverKind::Step::Variable), "ode45, cvode");
}

TEST(SolverTable, TheDocsTableListsTheSameSolversInTheSameOrder) {
  std::ifstream in(std::string(BLOCKRUN_SOURCE_DIR) + "/docs/diagram-format.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string docs = text.str();
  const auto from = docs.find("#### The solvers");
  ASSERT_NE(from, std::string::npos);
  const std::string section = docs.substr(from, docs.find("\n####", from + 1) - from);
  std::vector<std::string> listed;
  const std::regex row(R"(\n\| `([a-z0-9]+)`)");
  for (auto it = std::sregex_iterator(section.begin(), section.end(), row); it != std::sregex_iterator(); ++it)
    listed.push_back((*it)[1]);
  EXPECT_EQ(listed, solver_names());
}

TEST(SolverTable, ARateOfNoUseNamesTheVariableStepSolvers) {
  try {
    compile_text(diagram(R"({"name": "c", "type": "Constant", "params": {"value": 1}}, {"name": "log", "type": "ToWorkspace"})",
                         R"({"from": "c", "to": "log"})", R"({"dt": 0.1, "t_final": 1, "solver": "ode4", "rtol": 1e-8})"));
    FAIL() << "rtol with ode4 was accepted";
  } catch (const Error& e) {
    EXPECT_NE(e.hint().find("only the variable-step solvers (ode45, cvode)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace blockrun::testing
