# The OCP / MHE layer: generation-time computations on a problem (Riccati weight).
target_sources(rtigen_core PRIVATE riccati.cpp)
