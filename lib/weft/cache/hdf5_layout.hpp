#pragma once
// The weft cache file, <dir>/cache.h5: what the HDF5 writer writes and the reader expects. SI units throughout.
//
//   /                          attributes: format = "weft-cache" (UTF-8 string), format_version = 2 (int32),
//                              fps (float64, frames per second), frame_count (int32, complete frames F),
//                              is_writing (int32, 1 while a writer has the file open, 0 once it closed it)
//   /frames                    int32   [F]          frame numbers
//   /times                     float64 [F]          simulated time of each frame, s
//   /cloths/<name>/triangles   int32   [T x 3]      vertex indices of each triangle, 0-based
//   /cloths/<name>/positions   float64 [F x V x 3]  vertex positions, m; extendable along frames, one frame per chunk
//   /stats/<column>            float64 [F]          per-frame statistics, present when the run wrote any
//   /meta/scene, resolved_scene, weft_version, build, command_line   UTF-8 strings (scalar): what wrote the cache
//   /meta/asset_paths, asset_hashes                                  UTF-8 strings [A]: the files the scene read
//
// Complete frames: the root attribute frame_count F counts the complete frames (format_version 1, which has no
// such attribute: the length of /frames). Per frame the writer writes every per-frame dataset's row, flushes, then
// sets frame_count and flushes again: HDF5 writes a flush's metadata in an order of its own, so a run killed in the
// first flush can leave any dataset a row longer than another, while the second flush changes one metadata entry
// and is one write call. Readers read the first F rows only. A writer that closes cuts every dataset to F rows and
// sets is_writing = 0, so a closed cache has exactly F rows everywhere; a killed one may hold one more row, and a
// resumed run copies its complete frames into a new file rather than appending to it (metadata of the half-written
// frame could be on disk).
// Neither the writer nor the reader takes a file lock, so another process (a viewer, h5dump) can read a cache
// while a run writes it and sees the frames of the last flush; an open that coincides with a flush can fail, and
// is then worth retrying.
// The cloths (and statistics columns) are listed in the run's order: /cloths and /stats track link creation order.
// The file uses the earliest HDF5 format that holds it (superblock version 0), so any HDF5 1.8+ tool reads it.

namespace weft::cache {

/// value of the root attribute `format`
inline constexpr const char* kCacheFormat = "weft-cache";
/// value of the root attribute `format_version` written by this build, and the newest one it reads
inline constexpr int kCacheFormatVersion = 2;
/// root attribute: the number of complete frames (format_version 2)
inline constexpr const char* kFrameCountAttribute = "frame_count";
/// root attribute: 1 while a writer has the cache open, 0 after it closed it (format_version 2)
inline constexpr const char* kIsWritingAttribute = "is_writing";
/// name of the cache file inside an output directory
inline constexpr const char* kCacheFileName = "cache.h5";

}  // namespace weft::cache
