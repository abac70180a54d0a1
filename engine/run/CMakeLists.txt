# Running a Program: the step loop and the logs.
# Threads: the pictures a run's sinks draw at its end are made side by side (simulator.cpp).
blockrun_library(blockrun_run LINK blockrun_compile blockrun_io Threads::Threads)
