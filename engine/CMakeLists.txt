# The engine: what a block is (block, signal, params, registry), errors, expressions and the
# block library's documentation. It knows no block and no robot. Its subfolders are the
# pipeline's stages and what they use, each a library (lowest first).
# muparser: the expressions of parameters (docs/diagram-format.md#1-a-diagram-file).
blockrun_library(blockrun_engine LINK Eigen3::Eigen nlohmann_json::nlohmann_json muparser::muparser)
add_subdirectory(solvers)
add_subdirectory(io)
add_subdirectory(load)
add_subdirectory(compile)
add_subdirectory(run)
add_subdirectory(analysis)
add_subdirectory(testing)
