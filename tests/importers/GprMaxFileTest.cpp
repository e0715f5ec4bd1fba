#include <gtest/gtest.h>

#include <hdf5.h>

#include <cmath>
#include <fstream>
#include <vector>

#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/importers/GprMaxFile.hpp"

using namespace bauvox;
using namespace bauvox::importers;
namespace fs = std::filesystem;

namespace {

void attribute(hid_t where, const char* name, hid_t type, std::vector<double> values) {
    const hsize_t n = values.size();
    const hid_t space = n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr);
    const hid_t a = H5Acreate2(where, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_DOUBLE, values.data());
    H5Aclose(a);
    H5Sclose(space);
}

/// A gprMax-like file: dt, Iterations and a samples x traces Ez dataset, with knobs to break it.
fs::path makeFile(const fs::path& file, hsize_t samples, hsize_t traces, double dt, double iterations, bool withDataset = true) {
    const hid_t f = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    attribute(f, "dt", H5T_IEEE_F64LE, {dt});
    attribute(f, "Iterations", H5T_STD_I64LE, {iterations});
    attribute(f, "dx_dy_dz", H5T_IEEE_F64LE, {0.001, 0.001, 0.001});
    attribute(f, "rxsteps", H5T_STD_I64LE, {4, 0, 0});
    const hid_t rxs = H5Gcreate2(f, "rxs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const hid_t rx = H5Gcreate2(rxs, "rx1", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (withDataset) {
        const hsize_t dims[2] = {samples, traces};
        const hid_t space = H5Screate_simple(2, dims, nullptr);
        const hid_t d = H5Dcreate2(rx, "Ez", H5T_IEEE_F32LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        std::vector<float> data(samples * traces);
        for (hsize_t s = 0; s < samples; ++s) {
            for (hsize_t t = 0; t < traces; ++t) data[s * traces + t] = static_cast<float>(s * 10 + t);
        }
        H5Dwrite(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
        H5Dclose(d);
        H5Sclose(space);
    }
    H5Gclose(rx);
    H5Gclose(rxs);
    H5Fclose(f);
    return file;
}

std::string errorOf(const fs::path& file, const std::string& component = "Ez") {
    try {
        readGprMax(file, component);
    } catch (const Error& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST(GprMaxFile, ListsReceiversAndComponentsWithoutReadingTraces) {
    const GprMaxContents c = readGprMaxContents(test::sharedData("gpr/gprmax_synthetic/cylinder_Bscan_2D.h5"));
    EXPECT_EQ(c.version, "4.0.0b0");
    EXPECT_EQ(c.iterations, 637u);
    EXPECT_NEAR(c.dtSeconds, 4.71731e-12, 1e-17);
    EXPECT_EQ(c.cellSize, (std::array<double, 3>{0.002, 0.002, 0.002}));
    EXPECT_EQ(c.cells, (std::array<double, 3>{120, 105, 1}));
    EXPECT_DOUBLE_EQ(c.traceSpacing, 0.002);
    ASSERT_EQ(c.receivers.size(), 1u);
    EXPECT_EQ(c.receivers[0].name, "rx1");
    std::vector<std::string> names;
    for (const GprMaxComponent& component : c.receivers[0].components) {
        names.push_back(component.name);
        EXPECT_EQ(component.samples, 637u);
        EXPECT_EQ(component.traces, 64u);
    }
    EXPECT_EQ(names, (std::vector<std::string>{"Ex", "Ey", "Ez", "Hx", "Hy", "Hz"}));

    // Not gprMax output: a plain HDF5 volume.
    try {
        readGprMaxContents(test::sharedData("volume/hdf5/PMA_1x1x1.h5"));
        FAIL() << "a plain HDF5 file was listed as gprMax output";
    } catch (const FileError& e) {
        EXPECT_NE(std::string(e.what()).find("not gprMax output"), std::string::npos) << e.what();
    }
}

TEST(GprMaxFile, ReadsTheSyntheticCylinderBscan) {
    const fs::path file = test::sharedData("gpr/gprmax_synthetic/cylinder_Bscan_2D.h5");
    EXPECT_TRUE(isGprMaxOutput(file));
    const GprProfile p = readGprMax(file);
    EXPECT_EQ(p.samplesPerTrace, 637u);
    EXPECT_EQ(p.traceCount, 64u);
    EXPECT_NEAR(p.sampleIntervalNs, 4.71731e-3, 1e-8);
    EXPECT_DOUBLE_EQ(p.traceSpacing, 0.002);
    float peak = 0.0f;
    for (float v : p.amplitudes) peak = std::max(peak, std::abs(v));
    EXPECT_GT(peak, 0.0f);
    EXPECT_TRUE(std::isnan(p.relativePermittivity)) << "gprMax output does not record the medium";
    EXPECT_NO_THROW(readGprMax(file, "Hy"));
}

TEST(GprMaxFile, TransposesSamplesByTracesIntoTraces) {
    test::TempDir dir;
    const GprProfile p = readGprMax(makeFile(dir / "ok.h5", 20, 3, 1e-11, 20));
    EXPECT_EQ(p.samplesPerTrace, 20u);
    EXPECT_EQ(p.traceCount, 3u);
    EXPECT_FLOAT_EQ(p.trace(2)[7], 72.0f);
    EXPECT_NEAR(p.sampleIntervalNs, 0.01, 1e-12);
    EXPECT_NEAR(p.traceSpacing, 0.004, 1e-15);
}

TEST(GprMaxFile, MalformedFilesGiveClearErrors) {
    test::TempDir dir;
    EXPECT_NE(errorOf(makeFile(dir / "a.h5", 20, 3, 1e-11, 21)).find("20 samples per trace but \"Iterations\" says 21"), std::string::npos);
    EXPECT_NE(errorOf(makeFile(dir / "b.h5", 20, 3, -1.0, 20)).find("\"dt\""), std::string::npos);
    EXPECT_NE(errorOf(makeFile(dir / "c.h5", 20, 3, 1e-11, 20, false)).find("dataset /rxs/rx1/Ez not found"), std::string::npos);
    EXPECT_NE(errorOf(makeFile(dir / "d.h5", 20, 3, 1e-11, 20), "Ex").find("/rxs/rx1/Ex is missing"), std::string::npos);
    const fs::path notHdf5 = test::writeFile(dir / "e.h5", "not an hdf5 file");
    EXPECT_NE(errorOf(notHdf5).find("not an HDF5 file"), std::string::npos);
    // Truncated: the real file cut in half.
    const fs::path real = test::sharedData("gpr/gprmax_synthetic/cylinder_Bscan_2D.h5");
    const std::string bytes = test::readFile(real);
    const fs::path half = test::writeFile(dir / "half.h5", bytes.substr(0, bytes.size() / 2));
    EXPECT_NE(errorOf(half).find(half.string() + ": "), std::string::npos) << errorOf(half);
}
