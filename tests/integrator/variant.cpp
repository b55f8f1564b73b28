#include "variant.hpp"

extern "C" {
#include "variants.inc"
}

const Variant* find_variant(const std::string& prefix) {
  for (const Variant& v : kVariants)
    if (prefix == v.prefix) return &v;
  return nullptr;
}

std::vector<const Variant*> variants_of(const std::string& model, const std::string& method) {
  std::vector<const Variant*> r;
  for (const Variant& v : kVariants)
    if (model == v.model && method == v.method && v.intervals == 1) r.push_back(&v);
  return r;
}
