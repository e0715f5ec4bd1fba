#pragma once

// HDF5 C API helpers shared by the HDF5 and Fluent CFF readers: self-closing identifiers, error
// messages taken from HDF5's error stack (whose own printing is switched off), checked calls and
// attribute reading. Private to the importers library.

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bauvox/core/ScalarType.hpp"

namespace bauvox::importers::hdf5 {

/// Attributes with more elements than this are not read.
constexpr hsize_t kMaxAttributeElements = hsize_t{1} << 20;

/// An HDF5 identifier that closes itself (move-only).
class Hid {
public:
    Hid() = default;
    Hid(hid_t id, herr_t (*close)(hid_t)) noexcept : id_(id), close_(close) {}
    ~Hid() { reset(); }
    Hid(Hid&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
    Hid& operator=(Hid&& o) noexcept {
        if (this != &o) {
            reset();
            id_ = o.id_;
            close_ = o.close_;
            o.id_ = H5I_INVALID_HID;
        }
        return *this;
    }
    Hid(const Hid&) = delete;
    Hid& operator=(const Hid&) = delete;
    hid_t get() const noexcept { return id_; }
    bool valid() const noexcept { return id_ >= 0; }
    explicit operator bool() const noexcept { return valid(); }

private:
    void reset() noexcept {
        if (id_ >= 0 && close_ != nullptr) close_(id_);
        id_ = H5I_INVALID_HID;
    }
    hid_t id_ = H5I_INVALID_HID;
    herr_t (*close_)(hid_t) = nullptr;
};

/// Switches HDF5's own error printing off (per thread in thread-safe builds: call on every entry).
void silenceHdf5();
/// The outermost and innermost descriptions of HDF5's current error stack, then clears it.
std::string hdf5Error();
/// @p id, or FileError "cannot <what>: <HDF5's reason>".
Hid checked(const std::filesystem::path& file, hid_t id, herr_t (*close)(hid_t), const std::string& what);
/// FileError "cannot <what>: <HDF5's reason>" if @p status is negative.
void check(const std::filesystem::path& file, herr_t status, const std::string& what);
/// File access properties without file locking (read-only and network folders work).
Hid noLockingAccess(const std::filesystem::path& file);
/// Opens @p file read-only. @throws FileError (missing, empty, not HDF5, unreadable).
Hid openFile(const std::filesystem::path& file);
/// bauvox's name of a numeric HDF5 type ("float32", "uint64"), or its class ("string", ...);
/// @p numeric says whether it is an integer or floating-point type.
std::string typeName(hid_t type, bool* numeric = nullptr);
/// The dimensions of a simple dataspace (empty for a scalar one).
std::vector<std::uint64_t> shapeOf(hid_t space);
/// The first string of a string attribute (fixed or variable length); empty if unreadable.
std::string readString(hid_t attribute, hid_t fileType, hid_t space);
/// The native memory type a numeric dataset is read into, and the volume type it fills.
std::pair<hid_t, ScalarType> memoryType(hid_t fileType);

/// An attribute opened with its type and dataspace.
struct OpenAttribute {
    Hid attribute, type, space;
};
/// Attribute @p name of @p object, or nullopt if it is absent or cannot be opened.
std::optional<OpenAttribute> openAttribute(hid_t object, const char* name);
/// A numeric attribute as doubles, or nullopt if absent or not numeric.
std::optional<std::vector<double>> numericAttribute(hid_t object, const char* name);
/// A string attribute, or nullopt if absent or not a string.
std::optional<std::string> stringAttribute(hid_t object, const char* name);

/// The first string of the string dataset @p path, or nullopt if it is absent or not a string.
std::optional<std::string> stringDataset(hid_t location, const char* path);

}  // namespace bauvox::importers::hdf5
