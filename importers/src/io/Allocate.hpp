#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox::importers::io {

/// Allocates the volume a file's header describes; a refused size (a zero dimension, overflow, over
/// the memory limit) becomes a FileError naming @p file, so nothing large is allocated for a
/// hostile header.
inline std::shared_ptr<Volume> allocateVolume(const std::filesystem::path& file, const Dims3& dims, ScalarType type,
                                              std::size_t timeSteps = 1) {
    try {
        return std::make_shared<Volume>(dims, type, timeSteps);
    } catch (const LimitError& e) {
        throw FileError(file, e.what());
    }
}

/// Sets a volume's geometry from file values; invalid values become a FileError naming @p file.
inline void setGeometry(const std::filesystem::path& file, Volume& volume, const glm::dvec3& spacing,
                        const glm::dvec3& origin, const glm::dmat3& direction = glm::dmat3(1.0)) {
    try {
        volume.setSpacing(spacing);
        volume.setOrigin(origin);
        volume.setDirection(direction);
    } catch (const Error& e) {
        throw FileError(file, e.what());
    }
}

/// Runs @p body and turns a LimitError (overflow, memory limit) into a FileError naming @p file:
/// the public readers' promise that every failure names the file.
template <class F> auto namingLimits(const std::filesystem::path& file, F&& body) {
    try {
        return body();
    } catch (const LimitError& e) {
        throw FileError(file, e.what());
    }
}

}  // namespace bauvox::importers::io
