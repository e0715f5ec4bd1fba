// gprMax output (HDF5): root attributes dt, Iterations, dx_dy_dz, rxsteps; one group per
// receiver under /rxs holding a dataset per field component (iterations x traces when the
// A-scans of a B-scan were merged). Read with libhdf5's C API.

#include "bauvox/importers/GprMaxFile.hpp"

#include <hdf5.h>

#include <array>
#include <cmath>
#include <fstream>

#include "Hdf5Support.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/SizeLimits.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;

namespace {

// HDF5 identifiers that close themselves, and HDF5's own error printing switched off: shared with
// the HDF5 volume reader (Hdf5Support.hpp).
using Handle = hdf5::Hid;
using hdf5::silenceHdf5;

bool hasHdf5Signature(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::array<char, 8> head{};
    in.read(head.data(), head.size());
    static constexpr std::array<char, 8> signature{'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
    return in.gcount() == 8 && head == signature;
}

/// A numeric attribute of the root group with @p count elements, converted to double.
std::vector<double> readAttribute(hid_t root, const char* name, std::size_t count, const fs::path& file) {
    if (H5Aexists(root, name) <= 0) throw FileError(file, "attribute \"" + std::string(name) + "\" is missing (not gprMax output?)");
    const Handle attribute(H5Aopen(root, name, H5P_DEFAULT), H5Aclose);
    if (!attribute) throw FileError(file, "attribute \"" + std::string(name) + "\" cannot be opened");
    const Handle type(H5Aget_type(attribute.get()), H5Tclose);
    if (H5Tget_class(type.get()) != H5T_FLOAT && H5Tget_class(type.get()) != H5T_INTEGER) {
        throw FileError(file, "attribute \"" + std::string(name) + "\" is not numeric");
    }
    const Handle space(H5Aget_space(attribute.get()), H5Sclose);
    const hssize_t n = H5Sget_simple_extent_npoints(space.get());
    if (n != static_cast<hssize_t>(count)) {
        throw FileError(file, "attribute \"" + std::string(name) + "\" has " + std::to_string(n) + " values, expected " + std::to_string(count));
    }
    std::vector<double> values(count);
    if (H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, values.data()) < 0) {
        throw FileError(file, "attribute \"" + std::string(name) + "\" cannot be read");
    }
    return values;
}

}  // namespace

bool isGprMaxOutput(const fs::path& file) {
    if (!hasHdf5Signature(file)) return false;
    silenceHdf5();
    const Handle h(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!h) return false;
    return H5Aexists(h.get(), "gprMax") > 0 || H5Lexists(h.get(), "rxs", H5P_DEFAULT) > 0;
}

GprProfile readGprMax(const fs::path& file, const std::string& component, const std::string& receiver) {
    if (!fs::exists(file)) throw FileError(file, "no such file");
    if (!hasHdf5Signature(file)) throw FileError(file, "not an HDF5 file (no HDF5 signature)");
    silenceHdf5();
    const Handle h(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!h) throw FileError(file, "HDF5 cannot open the file (damaged or truncated)");
    const Handle root(H5Gopen2(h.get(), "/", H5P_DEFAULT), H5Gclose);
    if (!root) throw FileError(file, "HDF5 cannot open the root group");

    const double dt = readAttribute(root.get(), "dt", 1, file)[0];
    if (!(dt > 0.0) || !std::isfinite(dt) || dt > 1e-3) {
        throw FileError(file, "attribute \"dt\" = " + std::to_string(dt) + " s is not a valid time step");
    }
    double spacing = 0.0;
    if (H5Aexists(root.get(), "rxsteps") > 0 && H5Aexists(root.get(), "dx_dy_dz") > 0) {
        const auto steps = readAttribute(root.get(), "rxsteps", 3, file);
        const auto cell = readAttribute(root.get(), "dx_dy_dz", 3, file);
        double sq = 0.0;
        for (int i = 0; i < 3; ++i) sq += (steps[static_cast<std::size_t>(i)] * cell[static_cast<std::size_t>(i)]) * (steps[static_cast<std::size_t>(i)] * cell[static_cast<std::size_t>(i)]);
        spacing = std::isfinite(sq) ? std::sqrt(sq) : 0.0;
    }

    const std::string path = "/rxs/" + receiver + "/" + component;
    for (const std::string& part : {std::string("/rxs"), "/rxs/" + receiver, path}) {
        if (H5Lexists(h.get(), part.c_str(), H5P_DEFAULT) <= 0) throw FileError(file, "dataset " + path + " not found (" + part + " is missing)");
    }
    const Handle dataset(H5Dopen2(h.get(), path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dataset) throw FileError(file, path + " is not a dataset");
    const Handle type(H5Dget_type(dataset.get()), H5Tclose);
    if (H5Tget_class(type.get()) != H5T_FLOAT) throw FileError(file, path + " is not a floating-point dataset");
    const Handle space(H5Dget_space(dataset.get()), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank != 1 && rank != 2) throw FileError(file, path + " has rank " + std::to_string(rank) + ", expected 1 (A-scan) or 2 (B-scan)");
    std::array<hsize_t, 2> dims{1, 1};
    H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    const std::uint64_t samples = dims[0], traces = rank == 2 ? dims[1] : 1;
    if (samples < 2 || traces < 1) throw FileError(file, path + " is empty");
    if (H5Aexists(root.get(), "Iterations") > 0) {
        const double iterations = readAttribute(root.get(), "Iterations", 1, file)[0];
        if (iterations != static_cast<double>(samples)) {
            throw FileError(file, path + " has " + std::to_string(samples) + " samples per trace but \"Iterations\" says " +
                                      std::to_string(static_cast<long long>(iterations)));
        }
    }
    const std::uint64_t count = checkedMultiply(samples, traces, "gprMax B-scan size");
    checkAllocation(checkedMultiply(count, 2 * sizeof(float), "gprMax B-scan size"), "gprMax B-scan " + path);
    std::vector<float> stored(static_cast<std::size_t>(count));  // samples x traces, row-major
    if (H5Dread(dataset.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, stored.data()) < 0) {
        throw FileError(file, path + " cannot be read (damaged or truncated data)");
    }
    GprProfile p;
    p.samplesPerTrace = static_cast<std::size_t>(samples);
    p.traceCount = static_cast<std::size_t>(traces);
    p.sampleIntervalNs = dt * 1e9;
    p.traceSpacing = spacing;
    p.recordedTimeZeroNs = 0.0;
    p.antenna = "gprMax " + receiver + " " + component;
    p.amplitudes.resize(stored.size());
    for (std::size_t t = 0; t < p.traceCount; ++t) {
        for (std::size_t s = 0; s < p.samplesPerTrace; ++s) p.amplitudes[t * p.samplesPerTrace + s] = stored[s * p.traceCount + t];
    }
    for (float v : p.amplitudes) {
        if (!std::isfinite(v)) throw FileError(file, path + " holds values that are not finite numbers");
    }
    return p;
}

}  // namespace bauvox::importers
