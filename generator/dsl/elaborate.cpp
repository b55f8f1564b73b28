// Elaboration of model blocks (see elaborate.hpp and docs/dsl.md): the driver, names
// and scopes; the statements and expressions are in the elaborate_*.cpp files.
#include "dsl/elaborate.hpp"

#include "diagnostics/suggest.hpp"
#include "dsl/model_elaborator.hpp"

namespace rtigen::dsl {
namespace elab {

const char* what_name(Entry::What w) {
  switch (w) {
    case Entry::What::Const: return "a const";
    case Entry::What::State: return "a state";
    case Entry::What::Control: return "a control";
    case Entry::What::Param: return "a param";
    case Entry::What::Let: return "a let";
    case Entry::What::LoopVar: return "a loop variable";
    case Entry::What::Output: return "an output";
    case Entry::What::Def: return "a function";
    case Entry::What::Independent: return "the independent variable";
    case Entry::What::Table: return "a table";
    case Entry::What::External: return "an external function";
    case Entry::What::Failed: return "a name whose definition failed";
    case Entry::What::Algebraic: return "an algebraic state";
  }
  return "?";
}

// Where an expression starts (a binary node's own loc is its operator).
const SourceLoc& start_loc(const ast::Expr& x) {
  const ast::Expr* e = &x;
  while (e->kind == ast::Expr::Kind::Binary) e = e->args[0].get();
  return e->loc;
}

std::string elem_name(const std::string& n, long i) { return n + "[" + std::to_string(i) + "]"; }

model::Model ModelElaborator::run() {
  m_.name = block_.name;
  m_.loc = block_.loc;
  g_ = m_.graph.get();
  scopes_.emplace_back();
  prescan(block_.stmts, false);
  for (const Stmt& s : block_.stmts) {
    if (give_up_) break;
    try {
      stmt(s, 0);
    } catch (const Cascade&) {
      recover(s);
    } catch (Error& e) {
      errors_.add(std::move(e));
      recover(s);
    }
  }
  try {
    if (!give_up_) finish();
  } catch (Error& e) {
    errors_.add(std::move(e));
  }
  return std::move(m_);
}

// After a statement with an error: the loop scopes it was in are gone, and the names
// it (or its loop body) would have defined become Failed, so that their uses later on
// are not reported as unknown.
void ModelElaborator::recover(const Stmt& s) {
  failed_ = true;
  scopes_.resize(1);
  for (const std::string& n : open_) scopes_.front()[n].what = Entry::What::Failed;
  open_.clear();
  mark_failed(s, false);
}

void ModelElaborator::mark_failed(const Stmt& s, bool in_loop) {
  if (s.kind == Kind::For) {  // (its loop variable is local to it)
    for (const Stmt& b : s.body) mark_failed(b, true);
    return;
  }
  for (const ast::Binding& b : s.bindings) {
    const ast::Target& t = b.target;
    if (s.kind == Kind::Residual) {
      alg_failed_ = true;
    } else if (s.kind == Kind::Der) {
      der_failed_.insert(t.name);
    } else if (!scopes_.front().count(t.name) && !(in_loop && !t.index && s.kind != Kind::State &&
                                                   s.kind != Kind::Control && s.kind != Kind::Param)) {
      Entry& e = scopes_.front()[t.name];
      e.what = Entry::What::Failed;
      e.loc = t.loc;
    }
  }
}

// Every name the block defines anywhere, so that a miss can say "used before it is
// defined" (which is also how a would-be cycle shows up) rather than "unknown".
void ModelElaborator::prescan(const std::vector<Stmt>& stmts, bool in_loop) {
  for (const Stmt& s : stmts) {
    if (s.kind == Kind::For) { prescan(s.body, true); continue; }
    if (s.kind == Kind::Der || s.kind == Kind::Residual) continue;
    for (const ast::Binding& b : s.bindings) {
      bool local = in_loop && !b.target.index && s.kind != Kind::State &&
                   s.kind != Kind::Control && s.kind != Kind::Param;
      later_.emplace(b.target.name, std::make_pair(b.target.loc, local));
    }
  }
}

Entry* ModelElaborator::find(const std::string& n, const Frame& f) {
  if (f.params) {
    auto it = f.params->find(n);
    if (it != f.params->end()) return const_cast<Entry*>(&it->second);
    auto jt = scopes_.front().find(n);
    if (jt != scopes_.front().end() && jt->second.what == Entry::What::Failed) throw Cascade{};
    return jt == scopes_.front().end() ? nullptr : &jt->second;
  }
  for (auto s = scopes_.rbegin(); s != scopes_.rend(); ++s) {
    auto it = s->find(n);
    if (it != s->end()) {
      if (it->second.what == Entry::What::Failed) throw Cascade{};
      return &it->second;
    }
  }
  return nullptr;
}

std::string ModelElaborator::suggestion(const std::string& n, const Frame& f, bool call) const {
  std::vector<std::string> names;
  if (call) names = builtin_function_names();
  auto add = [&](const Scope& s) {
    for (const auto& kv : s)
      if (!call || kv.second.what == Entry::What::Def || kv.second.what == Entry::What::Table ||
          kv.second.what == Entry::What::External)
        names.push_back(kv.first);
  };
  if (f.params) add(*f.params);
  for (const Scope& s : scopes_) add(s);
  return diag::did_you_mean(n, names);
}

Entry& ModelElaborator::lookup(const std::string& n, const SourceLoc& loc, const Frame& f) {
  if (Entry* e = find(n, f)) return *e;
  if (find_builtin(n) || find_nonsmooth(n))
    throw Error(loc, "'" + n + "' is a function; call it as " + n + "(...)");
  auto it = later_.find(n);
  if (it != later_.end()) {
    if (it->second.second)
      throw Error(loc, "'" + n + "' is local to the for loop that defines it (at " +
                           to_string(it->second.first) + ") and is not visible here");
    throw Error(loc, "'" + n + "' is used before it is defined (at " +
                         to_string(it->second.first) + "); names must be defined before use");
  }
  throw Error(loc, "unknown name '" + n + "'" + suggestion(n, f));
}

void ModelElaborator::check_new_name(const std::string& n, const SourceLoc& loc) {
  if (is_builtin_name(n))
    throw Error(loc, "'" + n + "' is a built-in " + std::string(n == "pi" ? "constant" : "function") +
                         " and cannot be redefined");
  if (Entry* e = find(n, Frame{}))
    throw Error(loc, "'" + n + "' is already defined (as " + what_name(e->what) + " at " +
                         to_string(e->loc) + ")");
}

Entry& ModelElaborator::define(const std::string& n, const SourceLoc& loc, Entry::What w, Value v,
                               bool model_scope) {
  check_new_name(n, loc);
  Entry& e = (model_scope ? scopes_.front() : scopes_.back())[n];
  e.what = w;
  e.value = std::move(v);
  e.loc = loc;
  return e;
}

}  // namespace elab

std::vector<model::Model> elaborate(const ast::File& file, const std::string& file_name,
                                    const std::map<std::string, double>& overrides,
                                    diag::ErrorList& errors) {
  std::vector<model::Model> out;
  std::set<std::string> used;
  std::map<std::string, SourceLoc> names;
  long iterations = 0;
  for (const ast::Block& b : file.blocks) {
    if (b.kind != ast::Block::Kind::Model) continue;
    auto it = names.find(b.name);
    if (it != names.end())
      errors.add(Error(b.name_loc, "model '" + b.name + "' is already defined (at " +
                                       to_string(it->second) + ")"));
    names[b.name] = b.name_loc;
    out.push_back(elab::ModelElaborator(b, overrides, used, iterations, errors).run());
  }
  if (!errors.empty()) return out;  // (an override may name a const of a failed statement)
  if (out.empty()) throw Error({file_name, 1, 1}, "no model in this file (expected 'model NAME ... end')");
  for (const auto& kv : overrides)
    if (!used.count(kv.first))
      throw Error({"<command line>", 0, 0}, "override -D " + kv.first + ": no const named '" +
                                                kv.first + "' in any model");
  return out;
}

}  // namespace rtigen::dsl
