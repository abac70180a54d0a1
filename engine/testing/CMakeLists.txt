# BlockHarness: one block run on its own, for tests of its equations (a library of its own: the
# engine never uses it).
blockrun_library(blockrun_testing LINK blockrun_compile)
