// Everything a program embedding blockrun needs: load a diagram, register block types of its
// own, compile, run, and read logs as Eigen matrices.
//
//   blockrun::Registry registry = blockrun::standard_registry();
//   registry.add<MyBlock>();
//   auto diagram = blockrun::load_diagram("diagram.json", registry);
//   blockrun::Simulator sim(blockrun::compile(*diagram, registry));
//   blockrun::RunResult result = sim.run();
//   Eigen::MatrixXd q = sim.log("q_log");   // rows of [t, values...]
#pragma once

#include "blocks/library.hpp"
#include "engine/block.hpp"
#include "engine/describe.hpp"
#include "engine/load/schema.hpp"
#include "engine/error.hpp"
#include "engine/expression.hpp"
#include "engine/run/log.hpp"
#include "engine/load/diagram.hpp"
#include "engine/compile/program.hpp"
#include "engine/registry.hpp"
#include "engine/run/simulator.hpp"
#include "engine/run/op_file.hpp"
#include "blocks/pictures/diagram_drawing.hpp"
#include "blocks/pictures/plot.hpp"
#include "blocks/pictures/external_programs.hpp"
#include "blocks/pictures/report.hpp"
#include "blocks/pictures/thinning.hpp"
