# The programs' operator new over mimalloc's malloc (operator_new.cpp says why), linked by
# blockrun_use_program_allocator into the programs that link mimalloc.
add_library(blockrun_program_allocator OBJECT operator_new.cpp)
target_compile_options(blockrun_program_allocator PRIVATE -Wall -Wextra -Wpedantic)
