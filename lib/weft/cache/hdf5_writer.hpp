#pragma once
// Writes the HDF5 cache (layout in hdf5_layout.hpp) frame by frame, flushing after each frame so that a killed
// run leaves every completed frame readable.
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "weft/cache/hdf5_layout.hpp"
#include "weft/core/types.hpp"

namespace weft::cache {

/// What the cache stores once per cloth: its name (an HDF5 group name), vertex count and triangles.
struct ClothTopology {
  std::string name;
  int vertex_count = 0;
  Tris triangles;
};

/// What a cache records about the run that wrote it (/meta in hdf5_layout.hpp).
struct CacheMetadata {
  std::string scene;           ///< the scene file's text, as given
  std::string resolved_scene;  ///< the scene as weft read it, every default filled in (JSON)
  std::string weft_version, build, command_line;
  std::vector<std::string> asset_paths, asset_hashes;  ///< every file the scene reads, and its hash
};

/// Appends frames to `<dir>/cache.h5`. Not copyable; movable.
class Hdf5Writer {
 public:
  /// Creates (truncates) the file at `path` and writes each cloth's triangles and `meta`. Throws IoError naming the
  /// path.
  Hdf5Writer(const std::string& path, const std::vector<ClothTopology>& cloths, double fps,
             const CacheMetadata& meta = {});
  /// Opens the cache at `path` written for the same cloths to append to it after its first `keep_frames` frames
  /// (later ones are dropped: a resumed run writes them again). Every kept frame is read back first (checksums); a
  /// cache its writer did not close (a killed run) is first copied to a new file of its kept frames, renamed over
  /// it. IoError when it is unreadable or a kept frame is damaged, InputError when it is for other cloths or holds
  /// fewer frames.
  static Hdf5Writer reopen(const std::string& path, const std::vector<ClothTopology>& cloths, int keep_frames);
  /// Closes the file; never throws (call close() to see errors).
  ~Hdf5Writer();
  Hdf5Writer(Hdf5Writer&&) noexcept;
  Hdf5Writer& operator=(Hdf5Writer&&) noexcept;
  Hdf5Writer(const Hdf5Writer&) = delete;
  Hdf5Writer& operator=(const Hdf5Writer&) = delete;

  /// Appends one frame: frame number, time (s) and, per cloth in constructor order, positions (#V x 3, m); flushes,
  /// then commits it (root attribute frame_count) and flushes again.
  void write_frame(int frame, double time, const std::vector<const Vec3s*>& positions);
  /// Appends per-frame statistics as named scalar columns (same order every call), one row per frame: call it
  /// before each write_frame, which commits the row; the first call, before the first frame, names the columns.
  void write_stats(const std::vector<std::pair<std::string, double>>& columns);
  /// Called inside write_frame after the frame's rows are flushed and before frame_count commits them (a seam for
  /// crash tests).
  void set_before_commit(std::function<void(int frame)> hook);
  /// Cuts the datasets to the complete frames, marks the cache closed and closes the file, throwing IoError if HDF5
  /// reports an error (after a failed write it only closes); later calls do nothing.
  void close();

  /// the file's path, as given
  const std::string& path() const;
  /// number of frames written
  int frame_count() const;
  /// whether reopen() copied the kept frames into a new file (the cache was left open by a killed run)
  bool is_rebuilt() const;

 private:
  Hdf5Writer();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace weft::cache
