#pragma once
// The errors of one run, for stages that recover from an error and look for more:
// the parser skips to the next statement, elaboration goes on with the next one.
// The first kMaxErrors are kept; the next one ends the search (TooManyErrors).
#include <cstddef>
#include <vector>

#include "diagnostics/error.hpp"

namespace rtigen::diag {

// Thrown by ErrorList::add past kMaxErrors: unwinds the stage that was recovering.
struct TooManyErrors {};

class ErrorList {
 public:
  // Keeps `e`, or throws TooManyErrors (and remembers it) if kMaxErrors are kept.
  void add(Error e);
  bool empty() const { return errors_.empty(); }
  std::size_t size() const { return errors_.size(); }
  // An error is already kept on loc's line (a second one there is usually a
  // consequence of the first).
  bool on_line(const SourceLoc& loc) const;
  // The first error, carrying the others in `more` (and too_many); the list must not be
  // empty.
  Error combined() const;

 private:
  std::vector<Error> errors_;
  bool too_many_ = false;
};

}  // namespace rtigen::diag
