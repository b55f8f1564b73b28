#include "scenario_base.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "scenario.hpp"

namespace rtigen::sim {

namespace {

// dst's entries replaced (tables: merged) by src's, moved so they keep their source.
void merge(toml::table& dst, toml::table& src) {
  for (auto&& [k, v] : src) {
    toml::node* d = dst.get(k.str());
    if (d && d->is_table() && v.is_table()) {
      merge(*d->as_table(), *v.as_table());
      continue;
    }
    v.visit([&, key = std::string(k.str())](auto&& x) { dst.insert_or_assign(key, std::move(x)); });
  }
}

}  // namespace

bool apply_base(toml::table& root, const std::string& file, int depth) {
  toml::table* scen = root.get_as<toml::table>("scenario");
  const toml::node* b = scen ? scen->get("base") : nullptr;
  if (!b) return false;
  const std::string where = file + ":" + std::to_string(b->source().begin.line) + ": [scenario] base: ";
  if (!b->is_string()) throw ScenarioError(where + "expected a string (a scenario file)");
  if (depth >= 8) throw ScenarioError(where + "bases nest more than 8 deep (a cycle?)");
  const std::filesystem::path path =
      std::filesystem::path(file).parent_path() / std::string(b->as_string()->get());
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  if (!in || !std::filesystem::is_regular_file(path, ec))
    throw ScenarioError(where + "cannot read '" + path.string() + "'");
  std::ostringstream text;
  text << in.rdbuf();
  toml::table base;
  try {
    base = toml::parse(text.str(), path.string());
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path.string() << ":" << e.source().begin.line << ":" << e.source().begin.column
       << ": TOML syntax error: " << e.description();
    throw ScenarioError(os.str());
  }
  apply_base(base, path.string(), depth + 1);
  scen->erase("base");
  merge(base, root);
  root = std::move(base);
  return true;
}

}  // namespace rtigen::sim
