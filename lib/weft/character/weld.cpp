#include "weft/character/weld.hpp"

#include <algorithm>
#include <map>
#include <set>

namespace weft::character::detail {

namespace {

// The influences as a flat key; they arrive sorted, so equal lists give equal keys.
std::vector<double> key_of(const std::vector<Influence>& list) {
  std::vector<double> key;
  key.reserve(5 * list.size());
  for (const Influence& i : list)
    key.insert(key.end(), {double(i.node), i.weight, i.point.x(), i.point.y(), i.point.z()});
  return key;
}

}  // namespace

Welded weld(const std::vector<std::vector<Influence>>& influences, const Tris& triangles) {
  // Exporters split vertices at UV seams and hard edges (X, FBX); those copies have equal influences, and left
  // apart they would make the surface look open to anything that counts edges.
  std::map<std::vector<double>, int> merged_of_key;
  std::vector<int> merged(influences.size());
  std::vector<int> first_source;
  for (std::size_t s = 0; s < influences.size(); ++s) {
    const auto inserted = merged_of_key.emplace(key_of(influences[s]), static_cast<int>(first_source.size()));
    if (inserted.second) first_source.push_back(static_cast<int>(s));
    merged[s] = inserted.first->second;
  }

  Welded out;
  Tris kept;
  std::set<Tri> seen;
  for (const Tri& source : triangles) {
    Tri t = {merged[source[0]], merged[source[1]], merged[source[2]]};
    Tri sorted = t;
    std::sort(sorted.begin(), sorted.end());
    if (sorted[0] == sorted[1] || sorted[1] == sorted[2] || !seen.insert(sorted).second) {
      ++out.dropped_triangles;
      continue;
    }
    kept.push_back(t);
  }

  std::vector<int> welded_of_merged(first_source.size(), -1);
  for (const Tri& t : kept) {
    for (int k = 0; k < 3; ++k) welded_of_merged[t[k]] = 0;
  }
  int count = 0;
  for (std::size_t m = 0; m < first_source.size(); ++m) {
    if (welded_of_merged[m] < 0) continue;
    welded_of_merged[m] = count++;
    const std::vector<Influence>& list = influences[first_source[m]];
    out.influences.insert(out.influences.end(), list.begin(), list.end());
    out.influence_begin.push_back(static_cast<int>(out.influences.size()));
  }
  for (Tri& t : kept) {
    for (int k = 0; k < 3; ++k) t[k] = welded_of_merged[t[k]];
  }
  out.triangles = std::move(kept);
  out.source_to_welded.resize(influences.size());
  for (std::size_t s = 0; s < influences.size(); ++s) out.source_to_welded[s] = welded_of_merged[merged[s]];
  return out;
}

}  // namespace weft::character::detail
