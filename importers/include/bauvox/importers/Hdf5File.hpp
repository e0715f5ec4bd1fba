#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox::importers {

/// One attribute of an HDF5 group or dataset, as `bauvox info` shows it.
struct Hdf5Attribute {
    std::string name;
    /// "float64", "int32", ..., "string", or the HDF5 class ("compound", "enum", ...).
    std::string type;
    std::vector<std::uint64_t> shape;
    /// Numeric values (at most the first 16).
    std::vector<double> numbers;
    /// String value (the first, shortened to 200 characters).
    std::string text;
};

/// One dataset: its path, HDF5 shape (slowest dimension first) and element type.
struct Hdf5Dataset {
    std::string path;
    std::vector<std::uint64_t> shape;
    /// bauvox scalar type name ("float32", "int16", "int64", "uint64") for numeric datasets, else
    /// the HDF5 class ("string", "compound", "enum", "opaque", "reference", ...).
    std::string type;
    /// Integer or floating point: readable as a volume.
    bool numeric = false;
    /// "contiguous", "chunked" or "compact".
    std::string layout;
    std::vector<std::uint64_t> chunk;
    /// Filters of a chunked dataset ("deflate", "shuffle", ...).
    std::vector<std::string> filters;
    std::vector<Hdf5Attribute> attributes;
};

/// One group and its attributes.
struct Hdf5Group {
    std::string path;
    std::vector<Hdf5Attribute> attributes;
};

/// A group whose datasets form a numbered series (`t0000`, `t0001`, ... or `step_3`, ...): one
/// volume with a time step per dataset, in number order.
struct Hdf5Series {
    std::string group;
    std::vector<std::string> steps;
    std::vector<std::uint64_t> shape;
    std::string type;
};

/// The object tree of an HDF5 file, in name order, depth first.
struct Hdf5Tree {
    std::vector<Hdf5Group> groups;
    std::vector<Hdf5Dataset> datasets;
    std::vector<Hdf5Series> series;
    /// What readHdf5 reads without a dataset path: the first numeric 3-D or 4-D dataset or
    /// numbered series, else the first numeric 2-D dataset at least 8 x 8; empty if none.
    std::string defaultVolume;
};

/// Lists groups, datasets (shape, type, layout, filters, attributes) and numbered series
/// (hard links only; at most 64 levels and 100000 objects). @throws FileError.
Hdf5Tree listHdf5(const std::filesystem::path& file);

/// Options for readHdf5.
struct Hdf5ReadOptions {
    /// Path of a dataset (`/a/b`, the leading '/' optional) or of a series group; empty: the tree's
    /// defaultVolume.
    std::string dataset;
    /// Read only this time step of a series (or of a 4-D dataset); nullopt: all.
    std::optional<std::size_t> timeStep;
    /// Reports progress; returning false cancels with Cancelled.
    ProgressCallback progress;
};

/// Reads a numeric dataset or series as a volume. A dataset of shape (d0, d1, d2) has dims
/// [d2, d1, d0] (the last HDF5 dimension varies fastest, as bauvox's x); 2-D (d0, d1) gives
/// [d1, d0, 1], 1-D [n, 1, 1]; 4-D (t, d0, d1, d2) is a time series. Integers up to 32 bits and
/// floats keep their type, 64-bit integers become float64. Chunked and compressed (deflate,
/// shuffle, ...) datasets are read through the library.
///
/// Geometry from attributes on the dataset (or series group), else on its parent groups up to the
/// root, nearest first: `spacing`, `origin` (bauvox x, y, z order), `direction` (9 numbers, the
/// i, j, k axis vectors one after another), `dx_dy_dz` (gprMax, metres, in dataset dimension
/// order), `element_size_um` (ImageJ/ilastik, micrometres, in dataset dimension order),
/// `local_to_building` (16 numbers, row-major), `unit` (string), `times` (one per step) or `time`
/// on each step dataset.
/// @throws FileError (missing dataset, unsupported type or rank, too large, corrupt file); Cancelled.
std::shared_ptr<Volume> readHdf5(const std::filesystem::path& file, const Hdf5ReadOptions& options = {});

/// Writes @p volumes to an HDF5 file, atomically (docs/formats.md, "bauvox .h5"): one dataset per
/// volume, or a group of `t0000`, `t0001`, ... datasets for a time series, chunked and
/// deflate-compressed, with bauvox's attributes. readHdf5 reads them back bit-exact. Each volume
/// needs a unique non-empty name without '/'.
/// @throws FileError; Cancelled.
void writeHdf5(const std::filesystem::path& file, std::span<const Volume* const> volumes,
               const std::string& sourceFile = {}, const ProgressCallback& progress = {});

}  // namespace bauvox::importers
