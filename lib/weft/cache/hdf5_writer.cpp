#include "weft/cache/hdf5_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <set>

#include "weft/cache/cache_copy.hpp"
#include "weft/cache/hdf5_reader.hpp"
#include "weft/cache/hdf5_util.hpp"
#include "weft/core/check.hpp"
#include "weft/core/error.hpp"

namespace weft::cache {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3s must be contiguous doubles to be written in one call");
static_assert(sizeof(Tri) == 3 * sizeof(int) && sizeof(int) == 4, "Tris must be contiguous int32 triples");

namespace {

using detail::Hid;

// Rows per chunk of the one-dimensional per-frame datasets (/frames, /times, /stats/*): 8 KiB of doubles, so a
// long run does not grow a chunk index entry per frame per column.
constexpr hsize_t kRowsPerChunk = 1024;

// Positions are stored uncompressed. Measured on a 4096-vertex cloth over 48 frames (one flush per frame): plain
// writes took 6-14 ms for 4.84 MB, deflate level 1 with shuffle 80-125 ms (about 8x slower) for 4.07 MB (16%
// smaller); at 65,536 vertices, 71-89 ms against 2.1-2.3 s (about 25x) for 77 MB against 60 MB (22% smaller).
// (Synthetic drape-like motion; full-precision simulated doubles leave deflate little to find.)
constexpr int kPositionsDeflateLevel = 0;

// One chunk is one frame of one cloth (#V x 3 doubles, 96 KiB at 4096 vertices). The dataset's chunk cache is
// set to max(1 MiB, one chunk), 521 slots (a prime), w0 = 1 (evict fully written chunks first): a chunk cache too
// small for one chunk costs about 3x write speed when a compressed chunk is written in parts (measured: 339 ms
// against 115 ms for 48 frames of 4096 vertices written in 4 parts); whole uncompressed chunks, as written here,
// go straight to the file either way.
constexpr std::size_t kDefaultChunkCacheBytes = 1 << 20;
constexpr std::size_t kChunkCacheSlots = 521;

bool is_valid_link_name(const std::string& name) {
  return !name.empty() && name != "." && name.find('/') == std::string::npos;
}

}  // namespace

struct Hdf5Writer::Impl {
  struct Cloth {
    std::string name;
    int vertex_count = 0;
    Hid positions;
  };

  std::string path;
  Hid file;
  Hid frames;
  Hid times;
  Hid stats_group;
  std::vector<Cloth> cloths;
  std::vector<std::string> stat_names;
  std::vector<Hid> stat_columns;
  std::vector<double> staged_stats;
  bool is_stats_staged = false;
  int frame_count = 0;
  std::function<void(int)> before_commit;
  bool is_broken = false;   // an earlier write failed part-way: the datasets may disagree in length
  bool is_rebuilt = false;  // reopen copied the kept frames into a new file

  Hid file_access(const std::string& what) const {
    Hid fapl = checked(detail::property_list(H5P_FILE_ACCESS), what);
    H5AC_cache_config_t mdc;
    mdc.version = H5AC__CURR_CACHE_CONFIG_VERSION;
    check(H5Pget_mdc_config(fapl.get(), &mdc), what);
    mdc.incr_mode = H5C_incr__off;
    mdc.flash_incr_mode = H5C_flash_incr__off;
    mdc.decr_mode = H5C_decr__off;
    mdc.evictions_enabled = false;
    check(H5Pset_mdc_config(fapl.get(), &mdc), what);
    // No file lock, so that other processes (a viewer, h5dump) can read the cache while the run goes on; they see
    // the frames of the last flush. HDF5 would otherwise hold an exclusive lock until the writer closes.
    check(H5Pset_file_locking(fapl.get(), false, true), what);
    return fapl;
  }

  // A variable-length UTF-8 string type.
  Hid string_type(const std::string& what) const {
    Hid type = checked(Hid(H5Tcopy(H5T_C_S1), H5Tclose), what);
    check(H5Tset_size(type.get(), H5T_VARIABLE), what);
    check(H5Tset_cset(type.get(), H5T_CSET_UTF8), what);
    return type;
  }

  // A one-dimensional dataset of strings (rank 0 when `scalar`).
  void write_strings(hid_t parent, const char* name, const std::vector<std::string>& values, bool scalar,
                     const std::string& what) const {
    const Hid type = string_type(what);
    const hsize_t dims[1] = {values.size()};
    const Hid space =
        scalar ? checked(Hid(H5Screate(H5S_SCALAR), H5Sclose), what) : checked(detail::simple_space(1, dims), what);
    const Hid dataset = checked(
        Hid(H5Dcreate2(parent, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose), what);
    std::vector<const char*> pointers;
    for (const std::string& v : values) pointers.push_back(v.c_str());
    if (!pointers.empty())
      check(H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, pointers.data()), what);
  }

  void write_metadata(const CacheMetadata& meta) {
    const std::string what = "write the metadata of";
    const Hid group =
        checked(Hid(H5Gcreate2(file.get(), "meta", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose), what);
    write_strings(group.get(), "scene", {meta.scene}, true, what);
    write_strings(group.get(), "resolved_scene", {meta.resolved_scene}, true, what);
    write_strings(group.get(), "weft_version", {meta.weft_version}, true, what);
    write_strings(group.get(), "build", {meta.build}, true, what);
    write_strings(group.get(), "command_line", {meta.command_line}, true, what);
    write_strings(group.get(), "asset_paths", meta.asset_paths, false, what);
    write_strings(group.get(), "asset_hashes", meta.asset_hashes, false, what);
  }

  // Cuts `dataset` back to `rows` rows along its first dimension, when it has more.
  void cut_rows(hid_t dataset, hsize_t rows, const std::string& what) const {
    const Hid space = checked(Hid(H5Dget_space(dataset), H5Sclose), what);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 1 || rank > 3) fail(what);
    hsize_t dims[3];
    check(H5Sget_simple_extent_dims(space.get(), dims, nullptr), what);
    if (dims[0] <= rows) return;
    dims[0] = rows;
    check(H5Dset_extent(dataset, dims), what);
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw IoError("cannot " + what + " cache '" + path + "': " + detail::hdf5_error_reason());
  }
  void check(herr_t status, const std::string& what) const {
    if (status < 0) fail(what);
  }
  Hid checked(Hid id, const std::string& what) const {
    if (!id.is_valid()) fail(what);
    return id;
  }

  // Sets the int32 root attribute `name`, creating it when missing. Once it exists, a write changes one metadata
  // entry (the root group's object header), so a flush that follows is one write call: all or nothing at a kill.
  void set_root_int(const char* name, int value, const std::string& what) const {
    const htri_t exists = H5Aexists(file.get(), name);
    if (exists < 0) fail(what);
    Hid attribute;
    if (exists > 0) {
      attribute = checked(Hid(H5Aopen(file.get(), name, H5P_DEFAULT), H5Aclose), what);
    } else {
      const Hid scalar = checked(Hid(H5Screate(H5S_SCALAR), H5Sclose), what);
      attribute = checked(
          Hid(H5Acreate2(file.get(), name, H5T_STD_I32LE, scalar.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose), what);
    }
    check(H5Awrite(attribute.get(), H5T_NATIVE_INT, &value), what);
  }

  void flush(const std::string& what) const { check(H5Fflush(file.get(), H5F_SCOPE_LOCAL), what); }

  void write_root_attributes(double fps) {
    const std::string what = "write the root attributes of";
    const Hid scalar = checked(Hid(H5Screate(H5S_SCALAR), H5Sclose), what);

    const Hid str_type = checked(Hid(H5Tcopy(H5T_C_S1), H5Tclose), what);
    check(H5Tset_size(str_type.get(), H5T_VARIABLE), what);
    check(H5Tset_cset(str_type.get(), H5T_CSET_UTF8), what);
    const Hid format = checked(
        Hid(H5Acreate2(file.get(), "format", str_type.get(), scalar.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose), what);
    const char* format_value = kCacheFormat;
    check(H5Awrite(format.get(), str_type.get(), &format_value), what);

    const Hid version = checked(
        Hid(H5Acreate2(file.get(), "format_version", H5T_STD_I32LE, scalar.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose),
        what);
    const int version_value = kCacheFormatVersion;
    check(H5Awrite(version.get(), H5T_NATIVE_INT, &version_value), what);

    const Hid fps_attr = checked(
        Hid(H5Acreate2(file.get(), "fps", H5T_IEEE_F64LE, scalar.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose), what);
    check(H5Awrite(fps_attr.get(), H5T_NATIVE_DOUBLE, &fps), what);
  }

  // An empty one-dimensional dataset that grows by one row per frame.
  Hid create_rows(hid_t parent, const char* name, hid_t file_type, const std::string& what) const {
    const hsize_t dims[1] = {0};
    const hsize_t max_dims[1] = {H5S_UNLIMITED};
    const Hid space = checked(detail::simple_space(1, dims, max_dims), what);
    const Hid dcpl = checked(detail::property_list(H5P_DATASET_CREATE), what);
    const hsize_t chunk[1] = {kRowsPerChunk};
    check(H5Pset_chunk(dcpl.get(), 1, chunk), what);
    check(H5Pset_fletcher32(dcpl.get()), what);  // a damaged chunk fails to read instead of reading as data
    return checked(
        Hid(H5Dcreate2(parent, name, file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), H5Dclose), what);
  }

  // A group that lists its members in creation order (the run's order), not alphabetically.
  Hid create_ordered_group(const char* name, const std::string& what) const {
    const Hid gcpl = checked(detail::property_list(H5P_GROUP_CREATE), what);
    check(H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), what);
    return checked(Hid(H5Gcreate2(file.get(), name, H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose), what);
  }

  void add_cloth(hid_t cloths_group, const ClothTopology& topology) {
    const std::string what = "write cloth '" + topology.name + "' to";
    const Hid group = checked(
        Hid(H5Gcreate2(cloths_group, topology.name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose), what);

    const hsize_t tri_dims[2] = {topology.triangles.size(), 3};
    const Hid tri_space = checked(detail::simple_space(2, tri_dims), what);
    const Hid triangles = checked(
        Hid(H5Dcreate2(group.get(), "triangles", H5T_STD_I32LE, tri_space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
            H5Dclose),
        what);
    if (!topology.triangles.empty()) {
      check(H5Dwrite(triangles.get(), H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, topology.triangles.data()), what);
    }

    const hsize_t v = static_cast<hsize_t>(topology.vertex_count);
    const hsize_t dims[3] = {0, v, 3};
    const hsize_t max_dims[3] = {H5S_UNLIMITED, v, 3};
    const Hid space = checked(detail::simple_space(3, dims, max_dims), what);
    const Hid dcpl = checked(detail::property_list(H5P_DATASET_CREATE), what);
    const hsize_t chunk[3] = {1, v, 3};
    check(H5Pset_chunk(dcpl.get(), 3, chunk), what);
    // A checksum per chunk (Fletcher-32, in HDF5 since 1.4): a damaged frame reads as an error, not as positions.
    check(H5Pset_fletcher32(dcpl.get()), what);
    if (kPositionsDeflateLevel > 0) {
      check(H5Pset_shuffle(dcpl.get()), what);
      check(H5Pset_deflate(dcpl.get(), kPositionsDeflateLevel), what);
    }
    const std::size_t chunk_bytes = static_cast<std::size_t>(v) * 3 * sizeof(double);
    const Hid dapl = checked(detail::property_list(H5P_DATASET_ACCESS), what);
    check(H5Pset_chunk_cache(dapl.get(), kChunkCacheSlots, std::max(kDefaultChunkCacheBytes, chunk_bytes), 1.0), what);
    Hid positions = checked(
        Hid(H5Dcreate2(group.get(), "positions", H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, dcpl.get(), dapl.get()),
            H5Dclose),
        what);
    cloths.push_back(Cloth{topology.name, topology.vertex_count, std::move(positions)});
  }

  // Grows `dataset` along its first dimension to hold row `row`; rows past it (left by a killed run) stay.
  void hold_row(hid_t dataset, hsize_t row, const std::string& what) const {
    const Hid space = checked(Hid(H5Dget_space(dataset), H5Sclose), what);
    hsize_t dims[3];
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 1 || rank > 3) fail(what);
    check(H5Sget_simple_extent_dims(space.get(), dims, nullptr), what);
    if (dims[0] > row) return;
    dims[0] = row + 1;
    check(H5Dset_extent(dataset, dims), what);
  }

  // Writes `value` at row `row` of a one-dimensional dataset.
  void append_row(hid_t dataset, hsize_t row, hid_t memory_type, const void* value, const std::string& what) const {
    hold_row(dataset, row, what);
    const Hid file_space = checked(Hid(H5Dget_space(dataset), H5Sclose), what);
    const hsize_t start[1] = {row};
    const hsize_t count[1] = {1};
    check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr), what);
    const Hid memory_space = checked(detail::simple_space(1, count), what);
    check(H5Dwrite(dataset, memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT, value), what);
  }

  void append_positions(const Cloth& cloth, hsize_t row, const Vec3s& x, const std::string& what) const {
    const hsize_t v = static_cast<hsize_t>(cloth.vertex_count);
    hold_row(cloth.positions.get(), row, what);
    const Hid file_space = checked(Hid(H5Dget_space(cloth.positions.get()), H5Sclose), what);
    const hsize_t start[3] = {row, 0, 0};
    const hsize_t count[3] = {1, v, 3};
    check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr), what);
    const Hid memory_space = checked(detail::simple_space(3, count), what);
    check(H5Dwrite(cloth.positions.get(), H5T_NATIVE_DOUBLE, memory_space.get(), file_space.get(), H5P_DEFAULT,
                   x.data()->data()),
          what);
  }
};

Hdf5Writer::Hdf5Writer() : impl_(std::make_unique<Impl>()) {}

Hdf5Writer::Hdf5Writer(const std::string& path, const std::vector<ClothTopology>& cloths, double fps,
                       const CacheMetadata& meta)
    : impl_(std::make_unique<Impl>()) {
  detail::silence_hdf5_errors();
  Impl& m = *impl_;
  m.path = path;

  WEFT_CHECK_LT(0.0, fps);
  std::set<std::string> names;
  for (const ClothTopology& c : cloths) {
    if (!is_valid_link_name(c.name)) {
      throw InputError("cache '" + path + "': cloth name '" + c.name +
                       "' cannot name an HDF5 group (it must be non-empty, not '.', and contain no '/')");
    }
    if (!names.insert(c.name).second) {
      throw InputError("cache '" + path + "': two cloths are named '" + c.name + "'");
    }
    WEFT_CHECK_LT(0, c.vertex_count);
    for (const Tri& t : c.triangles) {
      for (int i : t) {
        WEFT_CHECK_LE(0, i);
        WEFT_CHECK_LT(i, c.vertex_count);
      }
    }
  }

  // Metadata evictions are off so that HDF5 writes metadata only in H5Fflush (once per frame): between flushes
  // the file on disk stays as the last flush left it, and new chunks go past its end. Otherwise a full metadata
  // cache could write a half-updated chunk index mid-frame. The cache then holds all metadata, about 250 bytes per
  // frame and cloth (measured: 18 MB more after 20,000 frames of 4 cloths; 0.3-0.7 ms per frame either way).
  // Evictions can only be off with automatic resizing off.
  const std::string what = "create";
  const Hid fapl = m.file_access(what);
  m.file = m.checked(Hid(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose), what);
  m.write_root_attributes(fps);
  m.write_metadata(meta);
  m.frames = m.create_rows(m.file.get(), "frames", H5T_STD_I32LE, what);
  m.times = m.create_rows(m.file.get(), "times", H5T_IEEE_F64LE, what);
  const Hid cloths_group = m.create_ordered_group("cloths", what);
  for (const ClothTopology& c : cloths) m.add_cloth(cloths_group.get(), c);
  m.set_root_int(kFrameCountAttribute, 0, what);
  m.set_root_int(kIsWritingAttribute, 1, what);
  // A run killed before its first frame still leaves a valid cache, of zero frames.
  m.flush("flush");
}

Hdf5Writer Hdf5Writer::reopen(const std::string& path, const std::vector<ClothTopology>& cloths, int keep_frames) {
  bool is_clean = false;
  {
    // The reader checks the file is a readable weft cache; then it must be this run's, and every kept frame must
    // read back (each chunk's Fletcher-32 checksum is checked on reading).
    const Hdf5Reader reader(path);
    if (reader.cloth_names().size() != cloths.size())
      throw InputError("cache '" + path + "' holds " + std::to_string(reader.cloth_names().size()) +
                       " cloths, the scene " + std::to_string(cloths.size()));
    for (std::size_t c = 0; c < cloths.size(); ++c) {
      if (reader.cloth_names()[c] != cloths[c].name || reader.vertex_count(int(c)) != cloths[c].vertex_count ||
          reader.triangles(int(c)) != cloths[c].triangles)
        throw InputError("cache '" + path + "': cloth " + std::to_string(c) + " ('" + reader.cloth_names()[c] +
                         "') is not the scene's cloth '" + cloths[c].name + "' (name, vertices or triangles differ)");
    }
    if (reader.frame_count() < keep_frames)
      throw InputError("cache '" + path + "' holds " + std::to_string(reader.frame_count()) + " frames, " +
                       std::to_string(keep_frames) + " are needed to resume");
    verify_frames(reader, first_indices(keep_frames));
    // A writer that did not close (a killed run) may have left metadata of an uncommitted frame half on disk, which
    // HDF5 could trip over when appending: such a cache is copied, its kept frames only, before going on.
    is_clean = reader.is_closed();
    if (!is_clean) copy_cache(reader, path + ".rebuild", cloths, keep_frames);
  }
  if (!is_clean && std::rename((path + ".rebuild").c_str(), path.c_str()) != 0)
    throw IoError("cannot rename '" + path + ".rebuild' to '" + path + "': " + std::strerror(errno));

  detail::silence_hdf5_errors();
  Hdf5Writer w;
  Impl& m = *w.impl_;
  m.path = path;
  m.is_rebuilt = !is_clean;
  const std::string what = "reopen";
  const Hid fapl = m.file_access(what);
  m.file = m.checked(Hid(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.get()), H5Fclose), what);
  // Marked open first, then cut back: a kill in between leaves a cache the next resume copies.
  m.set_root_int(kIsWritingAttribute, 1, what);
  m.flush(what);
  m.set_root_int(kFrameCountAttribute, keep_frames, what);
  m.flush(what);
  const auto open = [&](hid_t parent, const std::string& name) {
    return m.checked(Hid(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose), what);
  };
  m.frames = open(m.file.get(), "frames");
  m.times = open(m.file.get(), "times");
  for (const ClothTopology& c : cloths)
    m.cloths.push_back({c.name, c.vertex_count, open(m.file.get(), "cloths/" + c.name + "/positions")});
  if (H5Lexists(m.file.get(), "stats", H5P_DEFAULT) > 0) {
    m.stats_group = m.checked(Hid(H5Gopen2(m.file.get(), "stats", H5P_DEFAULT), H5Gclose), what);
    m.stat_names = Hdf5Reader(path).stat_names();
    for (const std::string& name : m.stat_names) m.stat_columns.push_back(open(m.stats_group.get(), name));
  }
  m.frame_count = keep_frames;
  return w;
}

Hdf5Writer::~Hdf5Writer() {
  try {
    close();
  } catch (...) {
    // The destructor must not throw; close() reports errors to callers who want them.
  }
}

Hdf5Writer::Hdf5Writer(Hdf5Writer&&) noexcept = default;
Hdf5Writer& Hdf5Writer::operator=(Hdf5Writer&&) noexcept = default;

void Hdf5Writer::write_stats(const std::vector<std::pair<std::string, double>>& columns) {
  WEFT_CHECK(impl_ && impl_->file.is_valid());
  Impl& m = *impl_;
  WEFT_CHECK(!m.is_stats_staged);  // one row per frame: write_frame must come between two write_stats
  if (m.stats_group.is_valid()) {
    WEFT_CHECK_EQ(columns.size(), m.stat_names.size());
    for (std::size_t i = 0; i < columns.size(); ++i) WEFT_CHECK_EQ(columns[i].first, m.stat_names[i]);
  } else {
    // Columns are named before the first frame, so every column has one row per frame.
    WEFT_CHECK_EQ(m.frame_count, 0);
    const std::string what = "create the statistics of";
    m.stats_group = m.create_ordered_group("stats", what);
    std::set<std::string> names;
    for (const auto& [name, value] : columns) {
      WEFT_CHECK(is_valid_link_name(name));
      WEFT_CHECK(names.insert(name).second);
      m.stat_columns.push_back(m.create_rows(m.stats_group.get(), name.c_str(), H5T_IEEE_F64LE, what));
      m.stat_names.push_back(name);
    }
  }
  m.staged_stats.clear();
  for (const auto& [name, value] : columns) m.staged_stats.push_back(value);
  m.is_stats_staged = true;
}

void Hdf5Writer::write_frame(int frame, double time, const std::vector<const Vec3s*>& positions) {
  WEFT_CHECK(impl_ && impl_->file.is_valid());
  Impl& m = *impl_;
  WEFT_CHECK_EQ(positions.size(), m.cloths.size());
  for (std::size_t c = 0; c < positions.size(); ++c) {
    WEFT_CHECK(positions[c] != nullptr);
    WEFT_CHECK_EQ(positions[c]->size(), static_cast<std::size_t>(m.cloths[c].vertex_count));
  }
  WEFT_CHECK(m.is_stats_staged == m.stats_group.is_valid());  // once columns exist, every frame has a row
  const std::string what = "write frame " + std::to_string(frame) + " to";
  if (m.is_broken) {
    throw IoError("cannot " + what + " cache '" + m.path + "': an earlier write to it failed");
  }

  m.is_broken = true;
  const hsize_t row = static_cast<hsize_t>(m.frame_count);
  for (std::size_t c = 0; c < m.cloths.size(); ++c) m.append_positions(m.cloths[c], row, *positions[c], what);
  for (std::size_t i = 0; i < m.stat_columns.size(); ++i) {
    m.append_row(m.stat_columns[i].get(), row, H5T_NATIVE_DOUBLE, &m.staged_stats[i], what);
  }
  m.append_row(m.times.get(), row, H5T_NATIVE_DOUBLE, &time, what);
  const std::int32_t frame_value = frame;
  m.append_row(m.frames.get(), row, H5T_NATIVE_INT32, &frame_value, what);
  // HDF5 writes a flush's metadata in an order of its own, so a kill inside it can leave some datasets a row
  // longer than others; the frame only counts once the root attribute frame_count says so, written alone.
  m.flush(what);
  if (m.before_commit) m.before_commit(frame);
  m.set_root_int(kFrameCountAttribute, m.frame_count + 1, what);
  m.flush(what);
  m.is_broken = false;
  m.is_stats_staged = false;
  ++m.frame_count;
}

void Hdf5Writer::set_before_commit(std::function<void(int frame)> hook) { impl_->before_commit = std::move(hook); }

void Hdf5Writer::close() {
  if (!impl_ || !impl_->file.is_valid()) return;
  Impl& m = *impl_;
  if (!m.is_broken) {
    // Rows past frame_count (a killed run's) are cut, then the cache is marked closed: its next writer can append
    // in place. After a failed write the mark stays, and a resume copies the complete frames instead.
    const std::string what = "close";
    const hsize_t rows = static_cast<hsize_t>(m.frame_count);
    for (const Impl::Cloth& c : m.cloths) m.cut_rows(c.positions.get(), rows, what);
    for (const Hid& column : m.stat_columns) m.cut_rows(column.get(), rows, what);
    m.cut_rows(m.times.get(), rows, what);
    m.cut_rows(m.frames.get(), rows, what);
    m.flush(what);
    m.set_root_int(kIsWritingAttribute, 0, what);
    m.flush(what);
  }
  bool is_ok = true;
  for (Impl::Cloth& c : m.cloths) is_ok = c.positions.close() && is_ok;
  for (Hid& column : m.stat_columns) is_ok = column.close() && is_ok;
  is_ok = m.stats_group.close() && is_ok;
  is_ok = m.times.close() && is_ok;
  is_ok = m.frames.close() && is_ok;
  is_ok = m.file.close() && is_ok;
  if (!is_ok) m.fail("close");
}

const std::string& Hdf5Writer::path() const { return impl_->path; }

int Hdf5Writer::frame_count() const { return impl_->frame_count; }

bool Hdf5Writer::is_rebuilt() const { return impl_->is_rebuilt; }

}  // namespace weft::cache
