// The errors of one run (see error_list.hpp).
#include "diagnostics/error_list.hpp"

namespace rtigen::diag {

void ErrorList::add(Error e) {
  if (static_cast<int>(errors_.size()) >= kMaxErrors) {
    too_many_ = true;
    throw TooManyErrors{};
  }
  errors_.push_back(std::move(e));
}

bool ErrorList::on_line(const SourceLoc& loc) const {
  for (const Error& e : errors_)
    if (e.loc.line == loc.line && e.loc.file == loc.file) return true;
  return false;
}

Error ErrorList::combined() const {
  Error first = errors_.front();
  first.more.assign(errors_.begin() + 1, errors_.end());
  first.too_many = too_many_;
  return first;
}

}  // namespace rtigen::diag
