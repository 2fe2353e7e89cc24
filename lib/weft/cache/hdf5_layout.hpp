#pragma once
// The weft cache file, <dir>/cache.h5: what the HDF5 writer writes and the reader expects. SI units throughout.
//
//   /                          attributes: format = "weft-cache" (UTF-8 string), format_version = 1 (int32),
//                              fps (float64, frames per second)
//   /frames                    int32   [F]          frame numbers
//   /times                     float64 [F]          simulated time of each frame, s
//   /cloths/<name>/triangles   int32   [T x 3]      vertex indices of each triangle, 0-based
//   /cloths/<name>/positions   float64 [F x V x 3]  vertex positions, m; extendable along frames, one frame per chunk
//   /stats/<column>            float64 [F]          per-frame statistics, present when the run wrote any
//   /meta/scene, resolved_scene, weft_version, build, command_line   UTF-8 strings (scalar): what wrote the cache
//   /meta/asset_paths, asset_hashes                                  UTF-8 strings [A]: the files the scene read
//
// Complete frames: the length F of /frames is the number of complete frames. For each frame the writer writes
// positions and statistics first, then /times, then /frames, then flushes the file; a run killed while writing a
// frame can leave the other datasets one row longer than /frames, and readers must read only the first F rows.
// Neither the writer nor the reader takes a file lock, so another process (a viewer, h5dump) can read a cache
// while a run writes it and sees the frames of the last flush; an open that coincides with a flush can fail, and
// is then worth retrying.
// The cloths (and statistics columns) are listed in the run's order: /cloths and /stats track link creation order.
// The file uses the earliest HDF5 format that holds it (superblock version 0), so any HDF5 1.8+ tool reads it.

namespace weft::cache {

/// value of the root attribute `format`
inline constexpr const char* kCacheFormat = "weft-cache";
/// value of the root attribute `format_version` written by this build, and the newest one it reads
inline constexpr int kCacheFormatVersion = 1;
/// name of the cache file inside an output directory
inline constexpr const char* kCacheFileName = "cache.h5";

}  // namespace weft::cache
