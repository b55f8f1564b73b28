#include "scenario_overrides.hpp"

#include <cctype>

#include "scenario.hpp"

namespace rtigen::sim {

namespace {

// One step of a key path: a name and the indices after it ("obstacle[1]" -> obstacle, {1}).
struct Step {
  std::string name;
  std::vector<std::size_t> index;
};

std::vector<Step> parse_path(const std::string& key, const std::string& origin) {
  auto bad = [&](const std::string& what) { throw ScenarioError(origin + ": " + what); };
  std::vector<Step> steps;
  std::size_t i = 0;
  while (true) {
    Step s;
    while (i < key.size() && key[i] != '.' && key[i] != '[') s.name += key[i++];
    if (s.name.empty()) bad("expected a key name at position " + std::to_string(i) + " of '" + key + "'");
    while (i < key.size() && key[i] == '[') {
      std::size_t close = key.find(']', i);
      std::string digits = close == std::string::npos ? "" : key.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.size() > 9 ||
          digits.find_first_not_of("0123456789") != std::string::npos)
        bad("expected [INDEX] (a number) after '" + s.name + "' in '" + key + "'");
      s.index.push_back(std::stoul(digits));
      i = close + 1;
    }
    steps.push_back(std::move(s));
    if (i == key.size()) return steps;
    if (key[i] != '.') bad("expected '.' or '[' at position " + std::to_string(i) + " of '" + key + "'");
    ++i;
  }
}

// The value, parsed as TOML with the override as its source; a bare word is a string.
toml::table parse_value(const std::string& value, const std::string& origin) {
  try {
    return toml::parse("v = " + value, origin);
  } catch (const toml::parse_error&) {
  }
  bool bare = !value.empty();
  for (char c : value)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '/' || c == ' '))
      bare = false;
  if (!bare)
    throw ScenarioError(origin + ": the value is not a TOML value (a string needs quotes: '\"...\"')");
  return toml::parse("v = \"" + value + "\"", origin);
}

// Element `i` of the array at `n` (reached by `what`).
toml::node& element(toml::node& n, std::size_t i, const std::string& what, const std::string& origin) {
  toml::array* a = n.as_array();
  if (!a) throw ScenarioError(origin + ": " + what + " is not an array");
  if (i >= a->size())
    throw ScenarioError(origin + ": " + what + " has " + std::to_string(a->size()) +
                        " entries (index " + std::to_string(i) + ")");
  return (*a)[i];
}

void apply_one(toml::table& root, const std::string& assignment) {
  const std::string origin = override_origin(assignment);
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos)
    throw ScenarioError(origin + ": expected KEY=VALUE, e.g. noise.dropout=0.1");
  const std::string key = assignment.substr(0, eq);
  std::vector<Step> steps = parse_path(key, origin);
  toml::table value_doc = parse_value(assignment.substr(eq + 1), origin);
  toml::node& value = *value_doc.get("v");

  toml::table* t = &root;
  std::string what;
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const Step& st = steps[s];
    what += (what.empty() ? "" : ".") + st.name;
    const bool last = s + 1 == steps.size();
    if (last && st.index.empty()) {  // replace (or add) the key's value
      value.visit([&](auto& v) { t->insert_or_assign(st.name, std::move(v)); });
      return;
    }
    toml::node* n = t->get(st.name);
    if (!n) {
      if (!st.index.empty()) throw ScenarioError(origin + ": " + what + " does not exist");
      n = &t->insert_or_assign(st.name, toml::table{}).first->second;
    }
    for (std::size_t k = 0; k < st.index.size(); ++k) {
      toml::node& e = element(*n, st.index[k], what, origin);
      what += "[" + std::to_string(st.index[k]) + "]";
      if (last && k + 1 == st.index.size()) {  // replace an element of an array
        toml::array& a = *n->as_array();
        value.visit([&](auto& v) { a.replace(a.begin() + static_cast<std::ptrdiff_t>(st.index[k]), std::move(v)); });
        return;
      }
      n = &e;
    }
    t = n->as_table();
    if (!t) throw ScenarioError(origin + ": " + what + " is not a table");
  }
}

}  // namespace

std::string override_origin(const std::string& assignment) { return "--set " + assignment; }

void apply_overrides(toml::table& root, const std::vector<std::string>& assignments) {
  for (const std::string& a : assignments) apply_one(root, a);
}

}  // namespace rtigen::sim
