// The names people bring from Simulink and bdsim, with what each is in this library, so that
// writing one as a block's type gets an answer (docs/diagram-format.md#names-from-simulink-and-bdsim).
// Simulink's names as its library browser shows them; bdsim's as its blocks are called in Python
// (bd.ZOH(...)), from petercorke/bdsim's src/bdsim/blocks and the Robotics Toolbox's
// roboticstoolbox/blocks. A name that is one of blockrun's types (Gain, Sum, Scope, ...) needs
// no entry; one that differs from a type only in case (bdsim's GAIN) has one all the same, so
// the answer says whose name it is.
#include "blocks/library.hpp"

namespace blockrun {

namespace {

struct Entry {
  const char* name;
  const char* type;  // "" when blockrun has no such block
  const char* note;
};

const Entry kSimulink[] = {
    // Sources
    {"Sine Wave", "Sine", "frequency in rad/s"},
    {"Signal Generator", "SignalGenerator", ""},
    {"Pulse Generator", "PulseGenerator", ""},
    {"Random Number", "RandomNumber", ""},
    {"Uniform Random Number", "UniformRandomNumber", ""},
    {"Band-Limited White Noise", "",
     "a RandomNumber with `std` sqrt(noise power / Ts) and \"sample_time\": Ts draws the same white noise"},
    {"Digital Clock", "Clock", "with a \"sample_time\""},
    {"From Workspace", "FromWorkspace", "inline time + data, a CSV file or a MAT-file"},
    {"Signal From Workspace", "FromWorkspace", "inline time + data, a CSV file or a MAT-file"},
    {"From File", "FromWorkspace", "a `file` ending in .mat reads a MAT-file"},
    {"Repeating Sequence", "", "a FromWorkspace plays a sequence once; a SignalGenerator repeats a sawtooth"},
    {"In1", "Inport", ""},
    // Sinks
    {"To Workspace", "ToWorkspace", ""},
    {"To File", "ToWorkspace", "with \"format\": \"mat\""},
    {"Floating Scope", "Scope", ""},
    {"Display", "", "a ToWorkspace logs the signal (blockrun --out DIR writes it)"},
    {"XY Graph", "", "log both signals with a ToWorkspace and plot one against the other"},
    {"Out1", "Outport", ""},
    {"Stop Simulation", "", "a run ends at simulation.t_final"},
    // Math Operations
    {"Add", "Sum", "with `signs`"},
    {"Subtract", "Sum", "with \"signs\": \"+-\""},
    {"Sum of Elements", "Sum", "with a single input (\"signs\": \"+\")"},
    {"Divide", "Product", "with \"ops\": \"*/\""},
    {"Matrix Multiply", "Product", "with \"multiplication\": \"matrix\""},
    {"Product of Elements", "Product", "with a single input (\"ops\": \"*\")"},
    {"Unary Minus", "Gain", "with \"gain\": -1"},
    {"Bias", "Sum", "of the signal and a Constant"},
    {"Math Function", "MathFunction", ""},
    {"Trigonometric Function", "MathFunction", "sin, cos or tan; a Fcn for the others"},
    {"Abs", "MathFunction", "with \"function\": \"abs\""},
    {"Sqrt", "MathFunction", "with \"function\": \"sqrt\""},
    {"Sign", "Fcn", "with \"expression\": \"sign(u1)\""},
    {"Rounding Function", "Fcn", "floor, ceil or round in an expression"},
    {"Dot Product", "", "a Product and a single-input Sum"},
    {"Vector Concatenate", "Mux", ""},
    {"Bus Creator", "Mux", "signals are real matrices: a Mux stacks column vectors"},
    {"Bus Selector", "Demux", "signals are real matrices: a Demux or a Selector picks elements"},
    {"Reshape", "", "signals keep their size; Transpose turns a row into a column"},
    // Continuous
    {"Transfer Fcn", "TransferFunction", ""},
    {"State-Space", "StateSpace", ""},
    {"Zero-Pole", "", "a TransferFunction with the polynomials multiplied out"},
    {"Derivative", "",
     "blockrun has no continuous derivative: a TransferFunction [1, 0] / [tau, 1], or a DiscreteDerivative"},
    {"Integrator Limited", "Integrator", "with `lower` and `upper`"},
    {"PID Controller", "PID", "continuous without a \"sample_time\""},
    {"Transport Delay", "TransportDelay", ""},
    {"Variable Transport Delay", "", "a TransportDelay has a fixed `delay`"},
    // Discrete
    {"Discrete-Time Integrator", "DiscreteIntegrator", ""},
    {"Discrete Derivative", "DiscreteDerivative", ""},
    {"Discrete Transfer Fcn", "DiscreteTransferFunction", "coefficients in descending powers of z"},
    {"Discrete Filter", "DiscreteTransferFunction",
     "coefficients in descending powers of z (pad the shorter one with zeros on the right)"},
    {"Discrete State-Space", "DiscreteStateSpace", ""},
    {"Discrete PID Controller", "PID", "with a \"sample_time\""},
    {"Unit Delay", "UnitDelay", ""},
    {"Integer Delay", "Delay", ""},
    {"Tapped Delay", "", "a Delay per tap, and a Mux"},
    {"Memory", "UnitDelay", "which holds the input of the previous step"},
    {"Zero-Order Hold", "ZeroOrderHold", ""},
    {"First-Order Hold", "", "a ZeroOrderHold holds; a FromWorkspace interpolates linearly"},
    // Discontinuities
    {"Rate Limiter", "RateLimiter", ""},
    {"Dead Zone", "DeadZone", ""},
    {"Saturation Dynamic", "", "a Saturation has fixed `lower` and `upper`; a MinMax pair takes them as inputs"},
    {"Backlash", "", "no block here keeps a play; a DeadZone is a gap without memory"},
    {"Coulomb & Viscous Friction", "Fcn", "with \"expression\": \"sign(u1)*(c + v*abs(u1))\""},
    // Logic and Bit Operations
    {"Relational Operator", "RelationalOperator", ""},
    {"Logical Operator", "LogicalOperator", ""},
    {"Compare To Constant", "RelationalOperator", "with a Constant on its second input"},
    {"Compare To Zero", "RelationalOperator", "with a Ground on its second input"},
    // Signal Routing
    {"Manual Switch", "", "a Switch whose control is a Constant, or a parameter set with --set"},
    {"Multiport Switch", "", "Switches in a chain"},
    // Lookup Tables
    {"1-D Lookup Table", "Lookup1D", ""},
    {"2-D Lookup Table", "Lookup2D", ""},
    {"Lookup Table", "Lookup1D", ""},
    {"n-D Lookup Table", "Lookup1D", "or a Lookup2D: one or two dimensions"},
    // User-Defined Functions
    {"MATLAB Function", "", "a Fcn evaluates an expression of u1..un, t and $NAMEs, not MATLAB code"},
    {"Interpreted MATLAB Function", "", "a Fcn evaluates an expression of u1..un, t and $NAMEs, not MATLAB code"},
    {"S-Function", "", "a program embedding blockrun adds its own block types (README.md, Embedding)"},
    // Ports & Subsystems
    {"Enabled Subsystem", "Subsystem", "with \"enable\": true"},
    {"Triggered Subsystem", "", "an enabled Subsystem (\"enable\": true) runs while its enable input is > 0"},
};

// bdsim's blocks (the _S ones are its sampled, discrete-time forms) and the Robotics Toolbox's
// arm blocks for it.
const Entry kBdsim[] = {
    // sources
    {"CONSTANT", "Constant", ""},
    {"TIME", "Clock", ""},
    {"STEP", "Step", ""},
    {"RAMP", "Ramp", ""},
    {"WAVEFORM", "SignalGenerator", "sine, square or sawtooth of `frequency` in Hz (no triangle)"},
    {"PIECEWISE", "FromWorkspace", "with inline `time` and `data` and \"interpolation\": \"zoh\""},
    // functions
    {"SUM", "Sum", ""},
    {"PROD", "Product", ""},
    {"GAIN", "Gain", ""},
    {"POW", "Fcn", "with \"expression\": \"u1^p\" (MathFunction's \"square\" for p = 2)"},
    {"CLIP", "Saturation", ""},
    {"FUNCTION", "Fcn", "which evaluates an expression of u1..un, t and $NAMEs, not Python code"},
    {"INTERPOLATE", "Lookup1D", ""},
    // continuous
    {"INTEGRATOR", "Integrator", ""},
    {"LTI_SS", "StateSpace", ""},
    {"LTI_SISO", "TransferFunction", ""},
    {"DERIV", "", "blockrun has no continuous derivative: a TransferFunction [1, 0] / [tau, 1], or a DiscreteDerivative"},
    {"DERIV2", "", "blockrun has no continuous derivative: a TransferFunction [1, 0] / [tau, 1], or a DiscreteDerivative"},
    // sampled (discrete)
    {"ZOH", "ZeroOrderHold", ""},
    {"INTEGRATOR_S", "DiscreteIntegrator", "which integrates by forward Euler by default, as bdsim's does"},
    {"DINTEGRATOR", "DiscreteIntegrator", "which integrates by forward Euler by default, as bdsim's does"},
    {"DERIV_S", "DiscreteDerivative", ""},
    {"LTI_SS_S", "DiscreteStateSpace", ""},
    {"LTI_SISO_S", "DiscreteTransferFunction", ""},
    {"PID_S", "PID", "with a \"sample_time\""},
    // connections
    {"MUX", "Mux", ""},
    {"DEMUX", "Demux", ""},
    {"INDEX", "Selector", "with 1-based `indices`"},
    {"ITEM", "", "signals are real matrices, not dictionaries"},
    {"DICT", "", "signals are real matrices, not dictionaries"},
    {"SUBSYSTEM", "Subsystem", ""},
    {"INPORT", "Inport", ""},
    {"OUTPORT", "Outport", ""},
    // displays and sinks
    {"SCOPE", "Scope", ""},
    {"SCOPEXY", "", "log both signals with a ToWorkspace and plot one against the other"},
    {"SCOPEXY1", "", "log the signal with a ToWorkspace and plot its elements against each other"},
    {"PRINT", "", "a ToWorkspace logs the signal (blockrun --out DIR writes it)"},
    {"WATCH", "", "a ToWorkspace logs the signal (blockrun --out DIR writes it)"},
    {"NULL", "Terminator", ""},
    {"STOP", "", "a run ends at simulation.t_final"},
    // linear algebra
    {"TRANSPOSE", "Transpose", ""},
    {"INVERSE", "Product", "with \"ops\": \"/\" and \"multiplication\": \"matrix\""},
    {"SLICE1", "Selector", "with 1-based `indices`"},
    {"NORM", "Fcn", "with \"expression\": \"sqrt(u1^2 + u2^2 + ...)\""},
    // the Robotics Toolbox's arm blocks
    {"FKINE", "DirectKinematics", "its `task` says which coordinates of the pose to output (and T the pose)"},
    {"JACOBIAN", "JacobianSubsystem", ""},
    {"IDYN", "InverseDynamics", ""},
    {"FDYN", "ForwardDynamics", "which gives qdd: Integrators make qd and q"},
    {"INERTIA", "ManipulatorDynamics", "its output B"},
    {"ARMPLOT", "ArmAnimation", ""},
};

}  // namespace

void add_foreign_names(Registry& registry) {
  for (const Entry& e : kSimulink) registry.add_alias_hint("Simulink", e.name, e.type, e.note);
  for (const Entry& e : kBdsim) registry.add_alias_hint("bdsim", e.name, e.type, e.note);
}

}  // namespace blockrun
