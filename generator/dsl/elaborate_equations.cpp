// Elaboration of the equations: let, output and der, the for loops that unroll them
// (vectors built element by element), and the checks at the end of a model block
// (see model_elaborator.hpp).
#include "dsl/model_elaborator.hpp"

namespace rtigen::dsl::elab {

// let and output, scalar/vector or one element of a vector built by a loop.
void ModelElaborator::let_def(const ast::Binding& b, int loop_depth, Entry::What w) {
  const ast::Target& t = b.target;
  const char* kw = w == Entry::What::Let ? "let" : "output";
  if (!t.index) {
    Value v = value(*b.value, Frame{});
    for (Expr e : v.elems) check_finite(e, b.value->loc, "the value");
    if (w == Entry::What::Output) {
      if (loop_depth > 0)
        throw Error(t.loc, "a whole output cannot be defined inside a for loop (define its "
                           "elements: output " + t.name + "[i] = ...)");
      define(t.name, t.loc, w, {}).first = static_cast<int>(m_.outputs.size());
      m_.outputs.push_back({t.name, v.elems, t.loc});
    } else {
      define(t.name, t.loc, w, v);
    }
    return;
  }
  if (loop_depth == 0)
    throw Error(t.loc, std::string("element definitions (") + kw + " " + t.name +
                           "[i] = ...) are only allowed inside a for loop");
  long i = integer(*t.index, Frame{}, "an index");
  if (i < 0 || i >= limits::kMaxVectorSize)
    throw Error(start_loc(*t.index), "index " + std::to_string(i) + " of '" + t.name + "' is out of range");
  Entry* e = find(t.name, Frame{});
  if (!e) {
    check_new_name(t.name, t.loc);
    e = &define(t.name, t.loc, w, {}, /*model_scope=*/true);
    e->open = true;
    e->value.vec = true;
    open_.push_back(t.name);
    if (w == Entry::What::Output) {
      e->first = static_cast<int>(m_.outputs.size());
      m_.outputs.push_back({t.name, {}, t.loc});
    }
  } else if (!e->open || e->what != w) {
    check_new_name(t.name, t.loc);  // reports the earlier definition
  }
  if (static_cast<long>(e->elem_locs.size()) <= i) {
    e->elem_locs.resize(i + 1);
    e->value.elems.resize(i + 1);
  }
  if (e->elem_locs[i].line != 0)
    throw Error(t.loc, "element " + elem_name(t.name, i) + " is defined twice (first at " +
                           to_string(e->elem_locs[i]) + ")");
  Expr v = scalar(*b.value, Frame{});
  check_finite(v, b.value->loc, "the value");
  e = find(t.name, Frame{});  // (scalar() cannot add entries, but stay safe)
  e->elem_locs[i] = t.loc;
  e->value.elems[i] = v;
}

void ModelElaborator::der(const ast::Binding& b) {
  const ast::Target& t = b.target;
  Entry& e = lookup(t.name, t.loc, Frame{});
  if (e.what == Entry::What::Algebraic)
    throw Error(t.loc, "'" + t.name + "' is an algebraic state: it has no der equation (its "
                       "value follows from the equations 0 = g(x, z, u, p))");
  if (e.what != Entry::What::State)
    throw Error(t.loc, "der needs a state, but '" + t.name + "' is " + what_name(e.what));
  long i = 0;
  if (e.value.vec && !t.index)
    throw Error(t.loc, "'" + t.name + "' is a vector of states: write der " + t.name + "[i] = ...");
  if (!e.value.vec && t.index)
    throw Error(t.loc, "'" + t.name + "' is not a vector and cannot be indexed");
  if (t.index) {
    i = integer(*t.index, Frame{}, "an index");
    long n = static_cast<long>(e.value.elems.size());
    if (i < 0 || i >= n)
      throw Error(start_loc(*t.index), "index " + std::to_string(i) + " is out of range for '" + t.name +
                                    "' (elements 0.." + std::to_string(n - 1) + ")");
  }
  std::size_t k = static_cast<std::size_t>(e.first + i);
  std::string name = m_.states[k].name;
  if (der_loc_[k].line != 0)
    throw Error(t.loc, "der " + name + " is defined twice (first at " + to_string(der_loc_[k]) + ")");
  Expr v = scalar(*b.value, Frame{});
  check_finite(v, b.value->loc, "the derivative");
  der_loc_[k] = t.loc;
  if (der_.size() <= k) der_.resize(m_.states.size());
  der_[k] = v;
}

void ModelElaborator::loop(const Stmt& s, int loop_depth) {
  const ast::Target& v = s.bindings[0].target;
  long lo = integer(*s.lo, Frame{}, "the loop start");
  long hi = integer(*s.hi, Frame{}, "the loop end");
  if (hi < lo - 1)
    throw Error(start_loc(*s.hi), "loop range " + std::to_string(lo) + ".." + std::to_string(hi) +
                               " runs backwards (ranges are inclusive and count upwards)");
  check_new_name(v.name, v.loc);
  iterations_ += hi - lo + 1;
  if (iterations_ > limits::kMaxLoopIterations && (give_up_ = true))
    throw Error(s.loc, "too many loop iterations (more than 1,000,000 in total)");
  for (long i = lo; i <= hi; ++i) {
    scopes_.emplace_back();
    Entry& e = scopes_.back()[v.name];
    e.what = Entry::What::LoopVar;
    e.value = one(g_->constant(static_cast<double>(i)));
    e.loc = v.loc;
    for (const Stmt& b : s.body) stmt(b, loop_depth + 1);
    scopes_.pop_back();
  }
  if (loop_depth == 0) close_vectors();
}

// At the end of an outermost loop, vectors built element by element are complete:
// every element 0..max must have been defined.
void ModelElaborator::close_vectors() {
  for (const std::string& n : open_) {
    Entry& e = scopes_.front()[n];
    for (std::size_t i = 0; i < e.elem_locs.size(); ++i)
      if (e.elem_locs[i].line == 0)
        throw Error(e.loc, "element " + elem_name(n, static_cast<long>(i)) + " of '" + n +
                               "' is never defined (it has elements 0.." +
                               std::to_string(e.elem_locs.size() - 1) + ")");
    e.open = false;
    if (e.what == Entry::What::Output) m_.outputs[e.first].values = e.value.elems;
  }
  open_.clear();
}

// The checks at the end of the block; every state without a der is reported, except
// those whose der statement had an error of its own.
void ModelElaborator::finish() {
  if (m_.states.empty() && !failed_)
    throw Error(block_.name_loc, "model '" + m_.name + "' declares no states");
  der_.resize(m_.states.size());
  for (std::size_t k = 0; k < m_.states.size(); ++k) {
    const std::string& name = m_.states[k].name;
    if (der_loc_[k].line == 0 && !der_failed_.count(name.substr(0, name.find('['))))
      errors_.add(Error(m_.states[k].loc, "state " + name + " has no der equation"));
  }
  m_.xdot = der_;
  if (m_.independent)
    for (Expr& e : m_.xdot) e = g_->div(e, m_.independent->rate);
  convexify_dynamics();  // (before the clock: its derivative stays exactly 1)
  add_clock_state();
  finish_algebraic();
}

}  // namespace rtigen::dsl::elab
