#include "weft/cache/hdf5_reader.hpp"

#include <algorithm>
#include <cstdint>
#include <filesystem>

#include "weft/cache/hdf5_util.hpp"
#include "weft/core/check.hpp"
#include "weft/core/error.hpp"

namespace weft::cache {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3s must be contiguous doubles to be read in one call");
static_assert(sizeof(Tri) == 3 * sizeof(int) && sizeof(int) == 4, "Tris must be contiguous int32 triples");

namespace {

using detail::Hid;

// Dimensions of a dataset's current extent; empty if HDF5 reports an error.
std::vector<hsize_t> extent_of(hid_t dataset) {
  const Hid space(H5Dget_space(dataset), H5Sclose);
  if (!space.is_valid()) return {};
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) return {};
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0) return {};
  return dims;
}

}  // namespace

struct Hdf5Reader::Impl {
  struct Cloth {
    std::string name;
    int vertex_count = 0;
    Hid triangles;
    Hid positions;
  };

  std::string path;
  Hid file;
  int format_version = 0;
  double fps = 0.0;
  Hid frames;
  Hid times;
  std::vector<Cloth> cloths;
  std::vector<std::string> cloth_names;
  std::vector<Hid> stat_columns;
  std::vector<std::string> stat_names;
  bool is_closed = false;

  [[noreturn]] void fail_open(const std::string& reason) const {
    throw IoError("cannot open cache '" + path + "': " + reason);
  }
  [[noreturn]] void fail_read(const std::string& what) const {
    throw IoError("cannot read " + what + " from cache '" + path + "': " + detail::hdf5_error_reason());
  }
  [[noreturn]] void damaged(const std::string& what) const {
    throw IoError("cache '" + path + "' is damaged: " + what);
  }

  Hid open_dataset(hid_t parent, const std::string& name, const std::string& full_name) const {
    if (H5Lexists(parent, name.c_str(), H5P_DEFAULT) <= 0) damaged("no dataset " + full_name);
    Hid dataset(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dataset.is_valid()) fail_read(full_name);
    return dataset;
  }

  std::vector<hsize_t> extent(hid_t dataset, const std::string& full_name) const {
    std::vector<hsize_t> dims = extent_of(dataset);
    if (dims.empty()) fail_read("the shape of " + full_name);
    return dims;
  }

  Hid open_attribute(const char* name) const {
    // Without `format` the file is some other HDF5 file; with it, a missing attribute means a damaged cache.
    if (H5Aexists(file.get(), name) <= 0) {
      if (std::string(name) == "format") fail_open("not a weft cache (no root attribute 'format')");
      damaged(std::string("no root attribute '") + name + "'");
    }
    Hid attribute(H5Aopen(file.get(), name, H5P_DEFAULT), H5Aclose);
    if (!attribute.is_valid()) fail_read(std::string("root attribute '") + name + "'");
    return attribute;
  }

  // Reads the root attribute `name`, a fixed- or variable-length string, into `out`; false if it is not a string.
  bool read_string_attribute(const char* name, std::string& out) const {
    const Hid attribute = open_attribute(name);
    const Hid type(H5Aget_type(attribute.get()), H5Tclose);
    if (!type.is_valid()) fail_read(std::string("root attribute '") + name + "'");
    if (H5Tget_class(type.get()) != H5T_STRING) return false;
    // HDF5 converts strings only between types of the same character set.
    const Hid memory_type(H5Tcopy(H5T_C_S1), H5Tclose);
    if (!memory_type.is_valid() || H5Tset_cset(memory_type.get(), H5Tget_cset(type.get())) < 0) {
      fail_read(std::string("root attribute '") + name + "'");
    }
    if (H5Tis_variable_str(type.get()) > 0) {
      H5Tset_size(memory_type.get(), H5T_VARIABLE);
      char* value = nullptr;
      if (H5Aread(attribute.get(), memory_type.get(), &value) < 0)
        fail_read(std::string("root attribute '") + name + "'");
      out = value != nullptr ? value : "";
      H5free_memory(value);
    } else {
      const std::size_t size = H5Tget_size(type.get());
      std::string value(size + 1, '\0');
      H5Tset_size(memory_type.get(), size + 1);
      if (H5Aread(attribute.get(), memory_type.get(), value.data()) < 0) {
        fail_read(std::string("root attribute '") + name + "'");
      }
      out = value.c_str();
    }
    return true;
  }

  template <class T>
  T read_scalar_attribute(const char* name, hid_t memory_type) const {
    const Hid attribute = open_attribute(name);
    const Hid type(H5Aget_type(attribute.get()), H5Tclose);
    const H5T_class_t cls = H5Tget_class(type.get());
    if (cls != H5T_INTEGER && cls != H5T_FLOAT) fail_open(std::string("root attribute '") + name + "' is not a number");
    T value{};
    if (H5Aread(attribute.get(), memory_type, &value) < 0) fail_read(std::string("root attribute '") + name + "'");
    return value;
  }

  // Names of the links in `group`, in creation order when the group tracks it, else in name order.
  std::vector<std::string> member_names(hid_t group, const std::string& full_name) const {
    const Hid gcpl(H5Gget_create_plist(group), H5Pclose);
    unsigned order_flags = 0;
    if (!gcpl.is_valid() || H5Pget_link_creation_order(gcpl.get(), &order_flags) < 0) fail_read(full_name);
    const H5_index_t index = (order_flags & H5P_CRT_ORDER_INDEXED) ? H5_INDEX_CRT_ORDER : H5_INDEX_NAME;
    H5G_info_t info;
    if (H5Gget_info(group, &info) < 0) fail_read(full_name);
    std::vector<std::string> names;
    for (hsize_t i = 0; i < info.nlinks; ++i) {
      const ssize_t size = H5Lget_name_by_idx(group, ".", index, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
      if (size < 0) fail_read(full_name);
      std::string name(static_cast<std::size_t>(size) + 1, '\0');
      if (H5Lget_name_by_idx(group, ".", index, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT) < 0) {
        fail_read(full_name);
      }
      name.resize(static_cast<std::size_t>(size));
      names.push_back(name);
    }
    return names;
  }

  Hid open_group(const char* name) const {
    Hid group(H5Gopen2(file.get(), name, H5P_DEFAULT), H5Gclose);
    if (!group.is_valid()) fail_read(std::string("/") + name);
    return group;
  }

  // The first `n` rows of a one-dimensional dataset.
  template <class T>
  std::vector<T> read_rows(hid_t dataset, hsize_t n, hid_t memory_type, const std::string& full_name) const {
    std::vector<T> values(static_cast<std::size_t>(n));
    if (n == 0) return values;
    const Hid file_space(H5Dget_space(dataset), H5Sclose);
    const hsize_t start[1] = {0};
    const hsize_t count[1] = {n};
    const Hid memory_space = detail::simple_space(1, count);
    if (!file_space.is_valid() || !memory_space.is_valid() ||
        H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr) < 0 ||
        H5Dread(dataset, memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT, values.data()) < 0) {
      fail_read(full_name);
    }
    return values;
  }

  // The complete frames: root attribute frame_count, read anew (format_version 1: the length of /frames).
  hsize_t frame_count() const {
    if (format_version < 2) return extent(frames.get(), "/frames").at(0);
    const int count = read_scalar_attribute<int>(kFrameCountAttribute, H5T_NATIVE_INT);
    if (count < 0) damaged(std::string("root attribute '") + kFrameCountAttribute + "' is " + std::to_string(count));
    return static_cast<hsize_t>(count);
  }

  // A per-frame dataset must hold at least the complete frames.
  void check_rows(hid_t dataset, const std::string& full_name) const {
    const std::vector<hsize_t> dims = extent(dataset, full_name);
    const hsize_t f = frame_count();
    if (dims[0] < f) {
      damaged(full_name + " has " + std::to_string(dims[0]) + " rows, /frames has " + std::to_string(f));
    }
  }
};

Hdf5Reader::Hdf5Reader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  detail::silence_hdf5_errors();
  Impl& m = *impl_;
  m.path = path;

  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) m.fail_open("no such file");
  if (std::filesystem::is_directory(status)) m.fail_open("it is a directory");
  if (H5Fis_hdf5(path.c_str()) <= 0) m.fail_open("not an HDF5 file");
  // No file lock, like the writer: HDF5 refuses a second open in one process whose locking setting differs.
  const Hid fapl = detail::property_list(H5P_FILE_ACCESS);
  if (!fapl.is_valid() || H5Pset_file_locking(fapl.get(), false, true) < 0) m.fail_open(detail::hdf5_error_reason());
  m.file = Hid(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose);
  if (!m.file.is_valid()) m.fail_open(detail::hdf5_error_reason());

  std::string format;
  if (!m.read_string_attribute("format", format))
    m.fail_open("not a weft cache (root attribute 'format' is not a string)");
  if (format != kCacheFormat) {
    m.fail_open("not a weft cache (root attribute 'format' is '" + format + "', expected '" + kCacheFormat + "')");
  }
  m.format_version = m.read_scalar_attribute<int>("format_version", H5T_NATIVE_INT);
  if (m.format_version < 1 || m.format_version > kCacheFormatVersion) {
    m.fail_open("format_version " + std::to_string(m.format_version) + " is not supported (this weft reads 1 to " +
                std::to_string(kCacheFormatVersion) + ")");
  }
  m.fps = m.read_scalar_attribute<double>("fps", H5T_NATIVE_DOUBLE);

  if (m.format_version >= 2) m.is_closed = m.read_scalar_attribute<int>(kIsWritingAttribute, H5T_NATIVE_INT) == 0;
  m.frames = m.open_dataset(m.file.get(), "frames", "/frames");
  if (m.extent(m.frames.get(), "/frames").size() != 1) m.damaged("/frames is not one-dimensional");
  m.check_rows(m.frames.get(), "/frames");
  m.times = m.open_dataset(m.file.get(), "times", "/times");
  m.check_rows(m.times.get(), "/times");

  if (H5Lexists(m.file.get(), "cloths", H5P_DEFAULT) <= 0) m.damaged("no group /cloths");
  const Hid cloths = m.open_group("cloths");
  for (const std::string& name : m.member_names(cloths.get(), "/cloths")) {
    const std::string prefix = "/cloths/" + name;
    const Hid group(H5Gopen2(cloths.get(), name.c_str(), H5P_DEFAULT), H5Gclose);
    if (!group.is_valid()) m.fail_read(prefix);
    Impl::Cloth cloth;
    cloth.name = name;
    cloth.triangles = m.open_dataset(group.get(), "triangles", prefix + "/triangles");
    const std::vector<hsize_t> tri_dims = m.extent(cloth.triangles.get(), prefix + "/triangles");
    if (tri_dims.size() != 2 || tri_dims[1] != 3) m.damaged(prefix + "/triangles is not T x 3");
    cloth.positions = m.open_dataset(group.get(), "positions", prefix + "/positions");
    const std::vector<hsize_t> dims = m.extent(cloth.positions.get(), prefix + "/positions");
    if (dims.size() != 3 || dims[2] != 3) m.damaged(prefix + "/positions is not F x V x 3");
    m.check_rows(cloth.positions.get(), prefix + "/positions");
    cloth.vertex_count = static_cast<int>(dims[1]);
    m.cloth_names.push_back(name);
    m.cloths.push_back(std::move(cloth));
  }

  if (H5Lexists(m.file.get(), "stats", H5P_DEFAULT) > 0) {
    const Hid stats = m.open_group("stats");
    for (const std::string& name : m.member_names(stats.get(), "/stats")) {
      Hid column = m.open_dataset(stats.get(), name, "/stats/" + name);
      m.check_rows(column.get(), "/stats/" + name);
      m.stat_names.push_back(name);
      m.stat_columns.push_back(std::move(column));
    }
  }
}

Hdf5Reader::~Hdf5Reader() = default;
Hdf5Reader::Hdf5Reader(Hdf5Reader&&) noexcept = default;
Hdf5Reader& Hdf5Reader::operator=(Hdf5Reader&&) noexcept = default;

const std::string& Hdf5Reader::path() const { return impl_->path; }

int Hdf5Reader::format_version() const { return impl_->format_version; }

double Hdf5Reader::fps() const { return impl_->fps; }

int Hdf5Reader::frame_count() const { return static_cast<int>(impl_->frame_count()); }

bool Hdf5Reader::is_closed() const { return impl_->is_closed; }

int Hdf5Reader::incomplete_rows() const {
  const hsize_t f = impl_->frame_count();
  hsize_t most = impl_->extent(impl_->frames.get(), "/frames").at(0);
  most = std::max(most, impl_->extent(impl_->times.get(), "/times").at(0));
  for (const Impl::Cloth& c : impl_->cloths) most = std::max(most, impl_->extent(c.positions.get(), c.name).at(0));
  for (const Hid& column : impl_->stat_columns) most = std::max(most, impl_->extent(column.get(), "/stats").at(0));
  return static_cast<int>(most - f);
}

std::vector<int> Hdf5Reader::frames() const {
  return impl_->read_rows<int>(impl_->frames.get(), impl_->frame_count(), H5T_NATIVE_INT, "/frames");
}

std::vector<double> Hdf5Reader::times() const {
  return impl_->read_rows<double>(impl_->times.get(), impl_->frame_count(), H5T_NATIVE_DOUBLE, "/times");
}

const std::vector<std::string>& Hdf5Reader::cloth_names() const { return impl_->cloth_names; }

int Hdf5Reader::cloth_index(const std::string& name) const {
  for (std::size_t c = 0; c < impl_->cloth_names.size(); ++c) {
    if (impl_->cloth_names[c] == name) return static_cast<int>(c);
  }
  return -1;
}

int Hdf5Reader::vertex_count(int cloth) const {
  WEFT_CHECK_LE(0, cloth);
  WEFT_CHECK_LT(static_cast<std::size_t>(cloth), impl_->cloths.size());
  return impl_->cloths[static_cast<std::size_t>(cloth)].vertex_count;
}

Tris Hdf5Reader::triangles(int cloth) const {
  WEFT_CHECK_LE(0, cloth);
  WEFT_CHECK_LT(static_cast<std::size_t>(cloth), impl_->cloths.size());
  const Impl::Cloth& c = impl_->cloths[static_cast<std::size_t>(cloth)];
  const std::string full_name = "/cloths/" + c.name + "/triangles";
  const std::vector<hsize_t> dims = impl_->extent(c.triangles.get(), full_name);
  Tris triangles(static_cast<std::size_t>(dims[0]));
  if (!triangles.empty() &&
      H5Dread(c.triangles.get(), H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, triangles.data()) < 0) {
    impl_->fail_read(full_name);
  }
  // weft writes triangles of distinct vertices within the cloth (mesh import rejects any other): the rest is damage.
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const Tri& tri = triangles[t];
    const bool is_in_range = std::all_of(tri.begin(), tri.end(), [&](int i) { return 0 <= i && i < c.vertex_count; });
    if (!is_in_range || tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
      impl_->damaged(full_name + ": triangle " + std::to_string(t) + " is (" + std::to_string(tri[0]) + " " +
                     std::to_string(tri[1]) + " " + std::to_string(tri[2]) + "), expected 3 distinct vertices in 0.." +
                     std::to_string(c.vertex_count - 1));
    }
  }
  return triangles;
}

Vec3s Hdf5Reader::positions(int cloth, int frame_index) const {
  WEFT_CHECK_LE(0, cloth);
  WEFT_CHECK_LT(static_cast<std::size_t>(cloth), impl_->cloths.size());
  WEFT_CHECK_LE(0, frame_index);
  WEFT_CHECK_LT(frame_index, frame_count());
  const Impl::Cloth& c = impl_->cloths[static_cast<std::size_t>(cloth)];
  const std::string full_name = "/cloths/" + c.name + "/positions";
  impl_->check_rows(c.positions.get(), full_name);

  const hsize_t v = static_cast<hsize_t>(c.vertex_count);
  Vec3s x(static_cast<std::size_t>(v));
  const Hid file_space(H5Dget_space(c.positions.get()), H5Sclose);
  const hsize_t start[3] = {static_cast<hsize_t>(frame_index), 0, 0};
  const hsize_t count[3] = {1, v, 3};
  const Hid memory_space = detail::simple_space(3, count);
  if (!file_space.is_valid() || !memory_space.is_valid() ||
      H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr) < 0 ||
      H5Dread(c.positions.get(), H5T_NATIVE_DOUBLE, memory_space.get(), file_space.get(), H5P_DEFAULT,
              x.data()->data()) < 0) {
    impl_->fail_read(full_name + " of frame index " + std::to_string(frame_index));
  }
  return x;
}

const std::vector<std::string>& Hdf5Reader::stat_names() const { return impl_->stat_names; }

std::vector<std::string> Hdf5Reader::meta(const std::string& name) const {
  const Impl& m = *impl_;
  const std::string full_name = "/meta/" + name;
  if (H5Lexists(m.file.get(), "meta", H5P_DEFAULT) <= 0) return {};
  const Hid group(H5Gopen2(m.file.get(), "meta", H5P_DEFAULT), H5Gclose);
  if (!group.is_valid()) m.fail_read("/meta");
  if (H5Lexists(group.get(), name.c_str(), H5P_DEFAULT) <= 0) return {};
  const Hid dataset = m.open_dataset(group.get(), name, full_name);
  const Hid space(H5Dget_space(dataset.get()), H5Sclose);
  const Hid type(H5Dget_type(dataset.get()), H5Tclose);
  if (!space.is_valid() || !type.is_valid()) m.fail_read(full_name);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) <= 0)
    m.damaged(full_name + " is not a variable-length string");
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  if (count < 0) m.fail_read(full_name);
  std::vector<char*> values(static_cast<std::size_t>(count), nullptr);
  const Hid memory_type(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!memory_type.is_valid() || H5Tset_size(memory_type.get(), H5T_VARIABLE) < 0 ||
      H5Tset_cset(memory_type.get(), H5T_CSET_UTF8) < 0)
    m.fail_read(full_name);
  if (count > 0 && H5Dread(dataset.get(), memory_type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    m.fail_read(full_name);
  std::vector<std::string> out;
  for (char* v : values) out.emplace_back(v != nullptr ? v : "");
  if (count > 0) H5Dvlen_reclaim(memory_type.get(), space.get(), H5P_DEFAULT, values.data());
  return out;
}

std::vector<double> Hdf5Reader::stat(const std::string& name) const {
  for (std::size_t i = 0; i < impl_->stat_names.size(); ++i) {
    if (impl_->stat_names[i] == name) {
      const std::string full_name = "/stats/" + name;
      impl_->check_rows(impl_->stat_columns[i].get(), full_name);
      return impl_->read_rows<double>(impl_->stat_columns[i].get(), impl_->frame_count(), H5T_NATIVE_DOUBLE, full_name);
    }
  }
  std::string known;
  for (const std::string& s : impl_->stat_names) known += (known.empty() ? "" : ", ") + s;
  throw InputError("cache '" + impl_->path + "' has no statistic '" + name +
                   "' (it has: " + (known.empty() ? std::string("none") : known) + ")");
}

}  // namespace weft::cache
