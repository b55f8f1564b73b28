// The small helpers of model::Model (model.hpp).
#include "model/model.hpp"

namespace rtigen::model {
namespace {

std::vector<sym::Expr> vars(const std::vector<Symbol>& symbols) {
  std::vector<sym::Expr> out;
  out.reserve(symbols.size());
  for (const Symbol& s : symbols) out.push_back(s.var);
  return out;
}

}  // namespace

std::vector<sym::Expr> Model::x_vars() const { return vars(states); }
std::vector<sym::Expr> Model::u_vars() const { return vars(controls); }
std::vector<sym::Expr> Model::p_vars() const { return vars(params); }
std::vector<sym::Expr> Model::z_vars() const { return vars(algebraics); }

const Output* Model::find_output(const std::string& name) const {
  for (const Output& o : outputs)
    if (o.name == name) return &o;
  return nullptr;
}

}  // namespace rtigen::model
