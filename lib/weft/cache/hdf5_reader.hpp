#pragma once
// Reads a cache written by Hdf5Writer (layout in hdf5_layout.hpp), also while the writer still appends to it.
#include <memory>
#include <string>
#include <vector>

#include "weft/cache/hdf5_layout.hpp"
#include "weft/core/types.hpp"

namespace weft::cache {

/// Read access to a cache file. Not copyable; movable.
class Hdf5Reader {
 public:
  /// Opens `path`; IoError naming it if the file is missing, not HDF5, not a weft cache, or damaged.
  explicit Hdf5Reader(const std::string& path);
  /// Closes the file; never throws.
  ~Hdf5Reader();
  Hdf5Reader(Hdf5Reader&&) noexcept;
  Hdf5Reader& operator=(Hdf5Reader&&) noexcept;
  Hdf5Reader(const Hdf5Reader&) = delete;
  Hdf5Reader& operator=(const Hdf5Reader&) = delete;

  /// the file's path, as given
  const std::string& path() const;
  /// root attribute `format_version`
  int format_version() const;
  /// root attribute `fps`, frames per second
  double fps() const;
  /// number of complete frames: root attribute frame_count (format 1: the length of /frames), read anew each call
  int frame_count() const;
  /// rows past the complete frames that some dataset holds: 0, or 1 where a run was killed inside a frame's write
  int incomplete_rows() const;
  /// whether its writer closed the cache (format 2, is_writing = 0); false for a running or killed run's cache
  bool is_closed() const;
  /// frame numbers of the complete frames
  std::vector<int> frames() const;
  /// simulated times of the complete frames, s
  std::vector<double> times() const;
  /// cloth names in the run's order; cloth indices below refer to this list
  const std::vector<std::string>& cloth_names() const;
  /// index of the cloth named `name` in cloth_names(), or -1
  int cloth_index(const std::string& name) const;
  /// vertex count of cloth `cloth`
  int vertex_count(int cloth) const;
  /// triangles of cloth `cloth`, 0-based vertex indices; IoError (damaged) for one outside 0..V-1 or repeating a vertex
  Tris triangles(int cloth) const;
  /// positions of cloth `cloth` at frame index `frame_index` (0 <= index < frame_count()), #V x 3, m
  Vec3s positions(int cloth, int frame_index) const;
  /// names of the per-frame statistics columns in the run's order (empty if the run wrote none)
  const std::vector<std::string>& stat_names() const;
  /// the statistics column `name`, one value per complete frame; InputError if there is no such column
  std::vector<double> stat(const std::string& name) const;
  /// the strings of /meta/<name> (one for a scalar); empty when the cache has no such entry
  std::vector<std::string> meta(const std::string& name) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace weft::cache
