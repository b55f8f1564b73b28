# The DSL front end: source files, lexer, parser, elaboration into model::Model and
# ocp::Problem.
target_sources(rtigen_core PRIVATE
  builtins.cpp
  elaborate_convexify.cpp
  ocp_convexify.cpp
  elaborate.cpp
  elaborate_algebraic.cpp
  elaborate_declarations.cpp
  elaborate_equations.cpp
  elaborate_expressions.cpp
  elaborate_externals.cpp
  elaborate_tables.cpp
  frontend.cpp
  lexer.cpp
  ocp_elaborate.cpp
  ocp_perstage.cpp
  mhe_elaborate.cpp
  parser.cpp
  rate_elaborate.cpp
  source.cpp)
