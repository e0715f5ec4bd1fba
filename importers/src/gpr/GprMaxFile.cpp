// gprMax output (HDF5): root attributes dt, Iterations, dx_dy_dz, rxsteps; one group per
// receiver under /rxs holding a dataset per field component (iterations x traces when the
// A-scans of a B-scan were merged). Read with libhdf5's C API.

#include "bauvox/importers/GprMaxFile.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>

#include "Hdf5Support.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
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
    if (H5Aexists(root, name) <= 0) throw FileError(file, "attribute " + quoteForMessage(std::string(name)) + " is missing (not gprMax output?)");
    const Handle attribute(H5Aopen(root, name, H5P_DEFAULT), H5Aclose);
    if (!attribute) throw FileError(file, "attribute " + quoteForMessage(std::string(name)) + " cannot be opened");
    const Handle type(H5Aget_type(attribute.get()), H5Tclose);
    if (H5Tget_class(type.get()) != H5T_FLOAT && H5Tget_class(type.get()) != H5T_INTEGER) {
        throw FileError(file, "attribute " + quoteForMessage(std::string(name)) + " is not numeric");
    }
    const Handle space(H5Aget_space(attribute.get()), H5Sclose);
    const hssize_t n = H5Sget_simple_extent_npoints(space.get());
    if (n != static_cast<hssize_t>(count)) {
        throw FileError(file, "attribute " + quoteForMessage(std::string(name)) + " has " + std::to_string(n) + " values, expected " + std::to_string(count));
    }
    std::vector<double> values(count);
    if (H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, values.data()) < 0) {
        throw FileError(file, "attribute " + quoteForMessage(std::string(name)) + " cannot be read");
    }
    return values;
}

/// Metres between traces: |rxsteps * dx_dy_dz|, 0 when either attribute is missing.
double traceSpacingOf(hid_t root, const fs::path& file) {
    if (H5Aexists(root, "rxsteps") <= 0 || H5Aexists(root, "dx_dy_dz") <= 0) return 0.0;
    const auto steps = readAttribute(root, "rxsteps", 3, file);
    const auto cell = readAttribute(root, "dx_dy_dz", 3, file);
    double sq = 0.0;
    for (std::size_t i = 0; i < 3; ++i) sq += (steps[i] * cell[i]) * (steps[i] * cell[i]);
    return std::isfinite(sq) ? std::sqrt(sq) : 0.0;
}

/// The root attribute "dt", checked. @throws FileError.
double timeStepOf(hid_t root, const fs::path& file) {
    const double dt = readAttribute(root, "dt", 1, file)[0];
    if (!(dt > 0.0) || !std::isfinite(dt) || dt > 1e-3) {
        throw FileError(file, "attribute \"dt\" = " + std::to_string(dt) + " s is not a valid time step");
    }
    return dt;
}

/// The names of the hard links in group @p group, in name order (soft and external links are not
/// followed: an external link would open another file).
std::vector<std::string> linkNames(hid_t group) {
    std::vector<std::string> names;
    const auto collect = [](hid_t, const char* name, const H5L_info_t* info, void* out) -> herr_t {
        if (info->type != H5L_TYPE_HARD) return 0;
        try {
            static_cast<std::vector<std::string>*>(out)->emplace_back(name);
        } catch (...) {
            return -1;  // no C++ exception may unwind through libhdf5's C frames
        }
        return 0;
    };
    H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect, &names);
    return names;
}

}  // namespace

GprMaxContents readGprMaxContents(const fs::path& file) {
    if (!isGprMaxOutput(file)) {
        throw FileError(file, fs::exists(file) ? "not gprMax output (an HDF5 file with a \"gprMax\" attribute or an /rxs group)" : "no such file");
    }
    const Handle h(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    const Handle root(H5Gopen2(h.get(), "/", H5P_DEFAULT), H5Gclose);
    if (!h || !root) throw FileError(file, "HDF5 cannot open the file (damaged or truncated)");
    GprMaxContents out;
    out.version = hdf5::stringAttribute(root.get(), "gprMax").value_or("");
    out.dtSeconds = timeStepOf(root.get(), file);
    if (const auto n = hdf5::numericAttribute(root.get(), "Iterations"); n && n->size() == 1 && (*n)[0] >= 0) {
        out.iterations = static_cast<std::uint64_t>((*n)[0]);
    }
    if (const auto v = hdf5::numericAttribute(root.get(), "dx_dy_dz"); v && v->size() == 3) std::copy(v->begin(), v->end(), out.cellSize.begin());
    if (const auto v = hdf5::numericAttribute(root.get(), "nx_ny_nz"); v && v->size() == 3) std::copy(v->begin(), v->end(), out.cells.begin());
    out.traceSpacing = traceSpacingOf(root.get(), file);
    if (H5Lexists(h.get(), "rxs", H5P_DEFAULT) <= 0) return out;
    const Handle rxs(H5Gopen2(h.get(), "rxs", H5P_DEFAULT), H5Gclose);
    if (!rxs) throw FileError(file, "/rxs is not a group");
    for (const std::string& name : linkNames(rxs.get())) {
        const Handle rx(H5Gopen2(rxs.get(), name.c_str(), H5P_DEFAULT), H5Gclose);
        if (!rx) continue;  // a dataset beside the receivers: not a receiver
        GprMaxReceiver receiver;
        receiver.name = name;
        if (const auto p = hdf5::numericAttribute(rx.get(), "Position"); p && p->size() == 3) {
            receiver.position = std::array<double, 3>{(*p)[0], (*p)[1], (*p)[2]};
        }
        for (const std::string& component : linkNames(rx.get())) {
            const Handle dataset(H5Dopen2(rx.get(), component.c_str(), H5P_DEFAULT), H5Dclose);
            if (!dataset) continue;
            const Handle space(H5Dget_space(dataset.get()), H5Sclose);
            const std::vector<std::uint64_t> shape = hdf5::shapeOf(space.get());
            if (shape.empty() || shape.size() > 2) continue;  // not a trace record
            receiver.components.push_back({component, shape[0], shape.size() == 2 ? shape[1] : 1});
        }
        out.receivers.push_back(std::move(receiver));
    }
    return out;
}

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

    const double dt = timeStepOf(root.get(), file);
    const double spacing = traceSpacingOf(root.get(), file);

    const std::string path = "/rxs/" + receiver + "/" + component;
    const std::string shown = escapeForMessage(path);  // receiver and component come from survey.json
    for (const std::string& part : {std::string("/rxs"), "/rxs/" + receiver, path}) {
        if (H5Lexists(h.get(), part.c_str(), H5P_DEFAULT) <= 0) throw FileError(file, "dataset " + shown + " not found (" + escapeForMessage(part) + " is missing)");
    }
    const Handle dataset(H5Dopen2(h.get(), path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dataset) throw FileError(file, shown + " is not a dataset");
    const Handle type(H5Dget_type(dataset.get()), H5Tclose);
    if (H5Tget_class(type.get()) != H5T_FLOAT) throw FileError(file, shown + " is not a floating-point dataset");
    const Handle space(H5Dget_space(dataset.get()), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank != 1 && rank != 2) throw FileError(file, shown + " has rank " + std::to_string(rank) + ", expected 1 (A-scan) or 2 (B-scan)");
    std::array<hsize_t, 2> dims{1, 1};
    H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    const std::uint64_t samples = dims[0], traces = rank == 2 ? dims[1] : 1;
    if (samples < 2 || traces < 1) throw FileError(file, shown + " is empty");
    if (H5Aexists(root.get(), "Iterations") > 0) {
        const double iterations = readAttribute(root.get(), "Iterations", 1, file)[0];
        if (iterations != static_cast<double>(samples)) {
            throw FileError(file, shown + " has " + std::to_string(samples) + " samples per trace but \"Iterations\" says " +
                                      std::to_string(static_cast<long long>(iterations)));
        }
    }
    const std::uint64_t count = checkedMultiply(samples, traces, "gprMax B-scan size");
    checkAllocation(checkedMultiply(count, 2 * sizeof(float), "gprMax B-scan size"), "gprMax B-scan " + path);
    std::vector<float> stored(static_cast<std::size_t>(count));  // samples x traces, row-major
    if (H5Dread(dataset.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, stored.data()) < 0) {
        throw FileError(file, shown + " cannot be read (damaged or truncated data)");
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
        if (!std::isfinite(v)) throw FileError(file, shown + " holds values that are not finite numbers");
    }
    return p;
}

}  // namespace bauvox::importers
