#pragma once
// "Did you mean ...?" for a misspelt name, function or keyword.
#include <string>
#include <vector>

namespace rtigen::diag {

// Levenshtein distance (insertions, deletions, substitutions).
int edit_distance(const std::string& a, const std::string& b);

// The candidate nearest to `name`, if it is close enough to be a likely misspelling:
// edit distance 1 for names of 3 or 4 characters, up to 2 for longer ones (names of
// 1 or 2 characters are too close to everything). The first of equally near ones;
// "" if none.
std::string nearest(const std::string& name, const std::vector<std::string>& candidates);

// "; did you mean 'x'?" for the nearest candidate, or "".
std::string did_you_mean(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace rtigen::diag
