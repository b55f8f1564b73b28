# The expression DAG, differentiation, sparsity and the interpreter.
target_sources(rtigen_core PRIVATE graph.cpp derivative.cpp external.cpp sparsity.cpp table.cpp)
