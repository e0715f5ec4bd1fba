#include "Hdf5Support.hpp"

#include <cstring>
#include <exception>

#include "bauvox/core/Error.hpp"

namespace bauvox::importers::hdf5 {

namespace fs = std::filesystem;

/// HDF5 prints its error stack to stderr by default; bauvox reports errors itself. (The setting is
/// per thread in thread-safe builds, so it is made on every entry.)
void silenceHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

/// The outermost and innermost descriptions of HDF5's current error stack, then clears it.
std::string hdf5Error() {
    struct Messages {
        std::string outer, inner;
    } m;
    H5Ewalk2(
        H5E_DEFAULT, H5E_WALK_DOWNWARD,
        [](unsigned n, const H5E_error2_t* e, void* data) -> herr_t {
            try {
                auto* msgs = static_cast<Messages*>(data);
                const std::string desc = e->desc ? e->desc : "";
                if (n == 0) msgs->outer = desc;
                msgs->inner = desc;
                return 0;
            } catch (...) {
                return -1;  // nothing may unwind through libhdf5
            }
        },
        &m);
    H5Eclear2(H5E_DEFAULT);
    if (m.outer.empty()) return "HDF5 error";
    return m.inner.empty() || m.inner == m.outer ? m.outer : m.outer + " (" + m.inner + ")";
}

/// @p id, or FileError "cannot <what>: <HDF5's reason>".
Hid checked(const fs::path& file, hid_t id, herr_t (*close)(hid_t), const std::string& what) {
    if (id < 0) throw FileError(file, "cannot " + what + ": " + hdf5Error());
    return Hid(id, close);
}

void check(const fs::path& file, herr_t status, const std::string& what) {
    if (status < 0) throw FileError(file, "cannot " + what + ": " + hdf5Error());
}

Hid noLockingAccess(const fs::path& file) {
    Hid fapl = checked(file, H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "create file access properties");
    // bauvox only reads (or writes a fresh file): no lock, so read-only and network folders work.
    H5Pset_file_locking(fapl.get(), false, true);
    return fapl;
}

Hid openFile(const fs::path& file) {
    silenceHdf5();
    std::error_code ec;
    if (!fs::exists(file, ec)) throw FileError(file, "no such file");
    if (!fs::is_regular_file(file, ec)) throw FileError(file, "is not a regular file");
    if (fs::file_size(file, ec) == 0) throw FileError(file, "file is empty");
    const htri_t isHdf5 = H5Fis_hdf5(file.c_str());
    if (isHdf5 == 0) throw FileError(file, "not an HDF5 file (no HDF5 signature)");
    if (isHdf5 < 0) throw FileError(file, "cannot read as HDF5: " + hdf5Error());
    const Hid fapl = noLockingAccess(file);
    return checked(file, H5Fopen(file.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose, "open as HDF5");
}

/// bauvox's name of a numeric HDF5 type, or its class name.
std::string typeName(hid_t type, bool* numeric) {
    if (numeric) *numeric = false;
    const H5T_class_t cls = H5Tget_class(type);
    const std::size_t size = H5Tget_size(type);
    switch (cls) {
        case H5T_INTEGER: {
            const bool isSigned = H5Tget_sign(type) == H5T_SGN_2;
            if (size != 1 && size != 2 && size != 4 && size != 8) return "integer" + std::to_string(size * 8);
            if (numeric) *numeric = true;
            return (isSigned ? "int" : "uint") + std::to_string(size * 8);
        }
        case H5T_FLOAT:
            if (numeric) *numeric = true;
            return size <= 4 ? (size == 4 ? "float32" : "float" + std::to_string(size * 8)) : "float64";
        case H5T_STRING: return "string";
        case H5T_COMPOUND: return "compound";
        case H5T_ENUM: return "enum";
        case H5T_OPAQUE: return "opaque";
        case H5T_REFERENCE: return "reference";
        case H5T_ARRAY: return "array";
        case H5T_VLEN: return "vlen";
        case H5T_BITFIELD: return "bitfield";
        case H5T_TIME: return "time";
        case H5T_NO_CLASS:
        case H5T_NCLASSES: return "unknown";
    }
    return "unknown";
}

std::vector<std::uint64_t> shapeOf(hid_t space) {
    const int rank = H5Sget_simple_extent_ndims(space);
    if (rank <= 0) return {};
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    return {dims.begin(), dims.end()};
}

/// Reads a string attribute or dataset element 0 (fixed or variable length).
std::string readString(hid_t attribute, hid_t fileType, hid_t space) {
    const hssize_t points = H5Sget_simple_extent_npoints(space);
    if (points <= 0 || static_cast<hsize_t>(points) > kMaxAttributeElements) return {};
    std::string out;
    if (H5Tis_variable_str(fileType) > 0) {
        Hid mem(H5Tcopy(H5T_C_S1), H5Tclose);
        // In the file's character set: HDF5 does not convert UTF-8 (h5py's strings) to ASCII.
        if (!mem.valid() || H5Tset_size(mem.get(), H5T_VARIABLE) < 0 || H5Tset_cset(mem.get(), H5Tget_cset(fileType)) < 0) return {};
        std::vector<char*> values(static_cast<std::size_t>(points), nullptr);
        if (H5Aread(attribute, mem.get(), values.data()) >= 0) {
            if (values[0] != nullptr) out = values[0];
            H5Dvlen_reclaim(mem.get(), space, H5P_DEFAULT, values.data());
        }
    } else {
        const std::size_t size = H5Tget_size(fileType);
        if (size == 0 || size > (std::size_t{1} << 16)) return {};
        // One byte more than stored: a NUL-terminated memory string keeps all `size` characters.
        Hid mem(H5Tcopy(H5T_C_S1), H5Tclose);
        if (!mem.valid() || H5Tset_size(mem.get(), size + 1) < 0 || H5Tset_cset(mem.get(), H5Tget_cset(fileType)) < 0) return {};
        std::vector<char> buffer((size + 1) * static_cast<std::size_t>(points) + 1, '\0');
        if (H5Aread(attribute, mem.get(), buffer.data()) >= 0) out.assign(buffer.data(), strnlen(buffer.data(), size));
    }
    H5Eclear2(H5E_DEFAULT);
    return out;
}

/// The native memory type a numeric dataset is read into, and the volume type it fills.
std::pair<hid_t, ScalarType> memoryType(hid_t fileType) {
    const std::size_t size = H5Tget_size(fileType);
    if (H5Tget_class(fileType) == H5T_FLOAT) {
        return size <= 4 ? std::pair{H5T_NATIVE_FLOAT, ScalarType::Float32} : std::pair{H5T_NATIVE_DOUBLE, ScalarType::Float64};
    }
    const bool isSigned = H5Tget_sign(fileType) == H5T_SGN_2;
    switch (size) {
        case 1: return isSigned ? std::pair{H5T_NATIVE_INT8, ScalarType::Int8} : std::pair{H5T_NATIVE_UINT8, ScalarType::UInt8};
        case 2: return isSigned ? std::pair{H5T_NATIVE_INT16, ScalarType::Int16} : std::pair{H5T_NATIVE_UINT16, ScalarType::UInt16};
        case 4: return isSigned ? std::pair{H5T_NATIVE_INT32, ScalarType::Int32} : std::pair{H5T_NATIVE_UINT32, ScalarType::UInt32};
        default: return {H5T_NATIVE_DOUBLE, ScalarType::Float64};  // 64-bit integers: exact up to 2^53
    }
}


/// Attribute @p name of @p object, or nullopt if it is absent or cannot be opened.
std::optional<OpenAttribute> openAttribute(hid_t object, const char* name) {
    if (H5Aexists(object, name) <= 0) {
        H5Eclear2(H5E_DEFAULT);
        return std::nullopt;
    }
    OpenAttribute a{Hid(H5Aopen(object, name, H5P_DEFAULT), H5Aclose), {}, {}};
    if (!a.attribute.valid()) return std::nullopt;
    a.type = Hid(H5Aget_type(a.attribute.get()), H5Tclose);
    a.space = Hid(H5Aget_space(a.attribute.get()), H5Sclose);
    if (!a.type.valid() || !a.space.valid()) return std::nullopt;
    return a;
}

/// A numeric attribute of @p object, or nullopt if absent or not numeric.
std::optional<std::vector<double>> numericAttribute(hid_t object, const char* name) {
    const auto a = openAttribute(object, name);
    if (!a) return std::nullopt;
    bool numeric = false;
    typeName(a->type.get(), &numeric);
    const hssize_t points = H5Sget_simple_extent_npoints(a->space.get());
    if (!numeric || points <= 0 || static_cast<hsize_t>(points) > kMaxAttributeElements) return std::nullopt;
    std::vector<double> v(static_cast<std::size_t>(points));
    if (H5Aread(a->attribute.get(), H5T_NATIVE_DOUBLE, v.data()) < 0) {
        H5Eclear2(H5E_DEFAULT);
        return std::nullopt;
    }
    return v;
}

std::optional<std::string> stringAttribute(hid_t object, const char* name) {
    const auto a = openAttribute(object, name);
    if (!a || H5Tget_class(a->type.get()) != H5T_STRING) return std::nullopt;
    return readString(a->attribute.get(), a->type.get(), a->space.get());
}

std::optional<std::string> stringDataset(hid_t location, const char* path) {
    if (H5Lexists(location, path, H5P_DEFAULT) <= 0) {
        H5Eclear2(H5E_DEFAULT);
        return std::nullopt;
    }
    const Hid dataset(H5Dopen2(location, path, H5P_DEFAULT), H5Dclose);
    if (!dataset.valid()) {
        H5Eclear2(H5E_DEFAULT);
        return std::nullopt;
    }
    const Hid type(H5Dget_type(dataset.get()), H5Tclose);
    const Hid space(H5Dget_space(dataset.get()), H5Sclose);
    if (!type.valid() || !space.valid() || H5Tget_class(type.get()) != H5T_STRING) return std::nullopt;
    const hssize_t points = H5Sget_simple_extent_npoints(space.get());
    if (points <= 0 || static_cast<hsize_t>(points) > kMaxAttributeElements) return std::nullopt;
    std::string out;
    if (H5Tis_variable_str(type.get()) > 0) {
        Hid mem(H5Tcopy(H5T_C_S1), H5Tclose);
        if (!mem.valid() || H5Tset_size(mem.get(), H5T_VARIABLE) < 0) return std::nullopt;
        std::vector<char*> values(static_cast<std::size_t>(points), nullptr);
        if (H5Dread(dataset.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0) {
            if (values[0] != nullptr) out = values[0];
            H5Dvlen_reclaim(mem.get(), space.get(), H5P_DEFAULT, values.data());
        }
    } else {
        const std::size_t size = H5Tget_size(type.get());
        if (size == 0 || size > (std::size_t{1} << 20)) return std::nullopt;
        Hid mem(H5Tcopy(H5T_C_S1), H5Tclose);
        if (!mem.valid() || H5Tset_size(mem.get(), size + 1) < 0) return std::nullopt;
        std::vector<char> buffer((size + 1) * static_cast<std::size_t>(points) + 1, '\0');
        if (H5Dread(dataset.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()) >= 0) {
            out.assign(buffer.data(), strnlen(buffer.data(), size));
        }
    }
    H5Eclear2(H5E_DEFAULT);
    return out;
}

}  // namespace bauvox::importers::hdf5
