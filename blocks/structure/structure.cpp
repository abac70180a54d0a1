// Subsystem, Inport and Outport (docs/diagram-format.md#46-structure) are structure: the engine flattens them before
// sorting, so they cost nothing at run time. They are declared here for the docs, the schema and
// the parameter checks.
#include "blocks/structure/structure.hpp"

namespace blockrun {

void add_structure_blocks(Registry& registry) {
  registry.add(
      BlockInfo("Subsystem", "structure",
                "Holds another diagram, inline or by path, whose Inport and Outport blocks become this block's "
                "ports, numbered in the order they are listed. It sees only its own `parameters` (values passed "
                "down are evaluated here and must name a parameter the inner diagram declares); robots are looked "
                "up outwards. A `sample_time` on the Subsystem is taken by every block inside that has none. "
                "Flattened before sorting: blocks inside are named by path (`jac/inv`), and a loop broken by a "
                "UnitDelay inside a subsystem is not an algebraic loop. With `enable: true` it is an enabled "
                "subsystem: an extra input `enable` (direct feedthrough, any size) lets its blocks run, all "
                "phases, only at the steps where some element of enable is > 0; while disabled its outputs hold "
                "the values of its last enabled step (zeros before the first) and its states, continuous ones "
                "included, are frozen, or with `on_enable: \"reset\"` go back to their initial values when it "
                "is enabled again. An enabled subsystem runs as one block in the execution order. With `trigger` "
                "(rising, falling or either) it is a triggered subsystem: an extra scalar input `trigger` makes "
                "it run (outputs, then the update of its discrete blocks, as one hit) once at each crossing of 0 "
                "in that direction and at no other time, its outputs holding between (zeros before the first); "
                "under zero crossing (ode45, cvode) a continuous trigger's crossing is located and the subsystem "
                "runs at that time t*, otherwise the trigger is compared between the subsystem's hits. Blocks "
                "inside may have no sample_time of their own and no continuous state; a sink inside records at "
                "each run, with its time. With `enable: true` as well (ports trigger, then enable) it runs at "
                "the trigger events while some element of enable is > 0 (docs/diagram-format.md#events).")
          .param(ParamSpec::json("diagram", nullptr, "a path to a diagram file, or an inline diagram object "
                                                     "(without 'simulation')"))
          .param(ParamSpec::json("parameters", Json::object(), "values for the inner diagram's parameters"))
          .param(ParamSpec::boolean("enable", false, "true: an enabled subsystem, with an input port 'enable'"))
          .param(ParamSpec::choice("on_enable", {"held", "reset"}, "held",
                                   "an enabled subsystem's states when it is enabled again: held, or reset to "
                                   "their initial values (needs enable: true)"))
          .param(ParamSpec::choice("trigger", {"rising", "falling", "either"}, "",
                                   "a triggered subsystem, with an input port 'trigger': run at each rising, "
                                   "falling or either crossing of 0")
                     .may_be_absent())
          .input("<Inport names>", "one input per Inport block inside, in listing order")
          .input("trigger", "with trigger, after the Inports: a scalar; the subsystem runs at each crossing")
          .input("enable", "with enable: true, after the others: the subsystem runs while an element is > 0")
          .output("<Outport names>", "one output per Outport block inside, in listing order")
          .structure(StructureRole::Subsystem));
  registry.add(BlockInfo("Inport", "structure",
                         "An input port of the subsystem whose diagram holds it; outputs what feeds that port.")
                   .param(ParamSpec::string("port", nullptr, "the port's name (default: this block's name)").may_be_absent())
                   .output("out", "the signal entering the subsystem")
                   .structure(StructureRole::Inport));
  registry.add(BlockInfo("Outport", "structure",
                         "An output port of the subsystem whose diagram holds it; the subsystem's output is what "
                         "feeds this block.")
                   .param(ParamSpec::string("port", nullptr, "the port's name (default: this block's name)").may_be_absent())
                   .input("in", "the signal leaving the subsystem")
                   .structure(StructureRole::Outport));
}

}  // namespace blockrun
