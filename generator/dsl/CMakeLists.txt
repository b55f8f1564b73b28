# The DSL front end (lexer, parser, elaboration into model::Model) and the model's
# helper methods.
target_sources(rtigen_core PRIVATE
  builtins.cpp
  diagnostics.cpp
  elaborate.cpp
  frontend.cpp
  lexer.cpp
  ocp_elaborate.cpp
  mhe_elaborate.cpp
  parser.cpp
  source.cpp
  ../model/model.cpp)
