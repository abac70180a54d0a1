# The solvers of continuous state (docs/diagram-format.md#31-continuous-time): one table of
# names, the fixed-step Runge-Kutta methods, and SUNDIALS' ARKODE (ode45) and CVODE (cvode),
# Debian's libsundials-dev.
blockrun_library(blockrun_solvers LINK blockrun_engine
  SUNDIALS::cvode_shared SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
