#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstring>
#include <map>

#include "ImporterTestSupport.hpp"
#include "TestSupport.hpp"
#include "bauvox/importers/Hdf5File.hpp"
#include "bauvox/importers/VolumeReader.hpp"

using namespace bauvox;
using namespace bauvox::importers;
namespace fs = std::filesystem;

namespace {

/// Writes HDF5 fixtures through the library's own C API, as other tools would.
class H5Writer {
public:
    explicit H5Writer(const fs::path& file) : file_(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT)) {
        EXPECT_GE(file_, 0);
    }
    ~H5Writer() { H5Fclose(file_); }
    H5Writer(const H5Writer&) = delete;
    H5Writer& operator=(const H5Writer&) = delete;

    void group(const std::string& path) { H5Gclose(H5Gcreate2(file_, path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)); }

    /// A dataset of @p shape holding @p values (memory type @p memType, stored as @p fileType),
    /// chunked and gzip-compressed when @p chunk is given.
    template <class T>
    void dataset(const std::string& path, const std::vector<hsize_t>& shape, const std::vector<T>& values, hid_t memType,
                 hid_t fileType, const std::vector<hsize_t>& chunk = {}) {
        const hid_t space = H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr);
        const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
        if (!chunk.empty()) {
            H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data());
            H5Pset_deflate(dcpl, 6);
        }
        const hid_t d = H5Dcreate2(file_, path.c_str(), fileType, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
        EXPECT_GE(d, 0) << path;
        EXPECT_GE(H5Dwrite(d, memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
        H5Dclose(d);
        H5Pclose(dcpl);
        H5Sclose(space);
    }

    void numbers(const std::string& object, const char* name, const std::vector<double>& v) {
        const hid_t o = H5Oopen(file_, object.c_str(), H5P_DEFAULT);
        const hsize_t n = v.size();
        const hid_t space = H5Screate_simple(1, &n, nullptr);
        const hid_t a = H5Acreate2(o, name, H5T_IEEE_F64BE, space, H5P_DEFAULT, H5P_DEFAULT);
        H5Awrite(a, H5T_NATIVE_DOUBLE, v.data());
        H5Aclose(a);
        H5Sclose(space);
        H5Oclose(o);
    }

    void text(const std::string& object, const char* name, const std::string& value) {
        const hid_t o = H5Oopen(file_, object.c_str(), H5P_DEFAULT);
        const hid_t type = H5Tcopy(H5T_C_S1);
        H5Tset_size(type, H5T_VARIABLE);
        const hid_t space = H5Screate(H5S_SCALAR);
        const hid_t a = H5Acreate2(o, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
        const char* p = value.c_str();
        H5Awrite(a, type, &p);
        H5Aclose(a);
        H5Sclose(space);
        H5Tclose(type);
        H5Oclose(o);
    }

    hid_t id() const { return file_; }

private:
    hid_t file_;
};

std::vector<float> ramp(std::size_t n, float offset = 0.0f) {
    std::vector<float> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = offset + 0.25f * static_cast<float>(i);
    return v;
}

Volume patterned(ScalarType type, const std::string& name, std::size_t steps = 1) {
    Volume v({5, 4, 3}, type, steps);
    for (std::size_t s = 0; s < steps; ++s) {
        visitScalarType(type, [&]<class T>(T) {
            auto values = v.mutableValues<T>(s);
            for (std::size_t i = 0; i < values.size(); ++i) {
                values[i] = static_cast<T>((static_cast<int>(i + 13 * s) * 37 % 251) - (std::is_signed_v<T> ? 100 : 0));
            }
            if constexpr (std::is_floating_point_v<T>) values[7] = static_cast<T>(1.0 / 3.0);
        });
    }
    v.setName(name);
    v.setUnit("degC");
    v.setSpacing({0.1, 0.2, 0.3});
    v.setOrigin({-1.0, 2.0, 0.5});
    v.setDirection(glm::dmat3(glm::dvec3(0, 1, 0), glm::dvec3(-1, 0, 0), glm::dvec3(0, 0, 1)));
    glm::dmat4 m(1.0);
    m[0][1] = 0.5;
    m[3] = {100.0, -50.0, 3.25, 1.0};
    v.setLocalToBuilding(m);
    if (steps > 1) {
        std::vector<double> times;
        for (std::size_t s = 0; s < steps; ++s) times.push_back(0.1 * static_cast<double>(s));
        v.setTimes(times);
    }
    return v;
}

void expectBitExact(const Volume& a, const Volume& b) {
    EXPECT_EQ(a.dims(), b.dims());
    EXPECT_EQ(a.scalarType(), b.scalarType());
    EXPECT_EQ(a.name(), b.name());
    EXPECT_EQ(a.unit(), b.unit());
    EXPECT_EQ(a.spacing(), b.spacing());
    EXPECT_EQ(a.origin(), b.origin());
    EXPECT_EQ(a.direction(), b.direction());
    EXPECT_EQ(a.localToBuilding(), b.localToBuilding());
    EXPECT_EQ(a.times(), b.times());
    ASSERT_EQ(a.timeStepCount(), b.timeStepCount());
    for (std::size_t s = 0; s < a.timeStepCount(); ++s) {
        ASSERT_EQ(a.bytes(s).size(), b.bytes(s).size());
        EXPECT_EQ(std::memcmp(a.bytes(s).data(), b.bytes(s).data(), a.bytes(s).size()), 0) << "step " << s;
    }
}

}  // namespace

TEST(Hdf5File, ReadsTheGprMaxLandmineModel) {
    const fs::path file = test::sharedData("volume/hdf5/PMA_1x1x1.h5");
    const auto v = readVolume(file);
    EXPECT_EQ(v->name(), "data");
    EXPECT_EQ(v->dims(), (Dims3{33, 64, 140}));  // HDF5 (140, 64, 33): the last dimension is x
    EXPECT_EQ(v->scalarType(), ScalarType::Int16);
    EXPECT_EQ(v->spacing(), glm::dvec3(0.001));  // root attribute dx_dy_dz
    std::map<int, int> histogram;
    for (const std::int16_t x : v->values<std::int16_t>()) ++histogram[x];
    EXPECT_EQ(histogram, (std::map<int, int>{{-1, 67360}, {0, 816}, {1, 52166}, {2, 62806}, {3, 112532}}));
    const Hdf5Tree tree = listHdf5(file);
    ASSERT_EQ(tree.datasets.size(), 1u);
    EXPECT_EQ(tree.datasets[0].shape, (std::vector<std::uint64_t>{140, 64, 33}));
    EXPECT_EQ(tree.datasets[0].type, "int16");
    EXPECT_EQ(tree.defaultVolume, "/data");
    ASSERT_EQ(tree.groups.size(), 1u);
    ASSERT_EQ(tree.groups[0].attributes.size(), 1u);
    EXPECT_EQ(tree.groups[0].attributes[0].name, "dx_dy_dz");
    EXPECT_EQ(tree.groups[0].attributes[0].numbers, (std::vector<double>{0.001, 0.001, 0.001}));
}

TEST(Hdf5File, BrowsesTheGprMaxBscanAndTheFluentRoom) {
    const Hdf5Tree bscan = listHdf5(test::sharedData("gpr/gprmax_synthetic/cylinder_Bscan_2D.h5"));
    EXPECT_EQ(bscan.defaultVolume, "/rxs/rx1/Ex");
    EXPECT_EQ(bscan.datasets.size(), 6u);
    const auto ez = readHdf5(test::sharedData("gpr/gprmax_synthetic/cylinder_Bscan_2D.h5"), {.dataset = "rxs/rx1/Ez", .timeStep = std::nullopt, .progress = {}});
    EXPECT_EQ(ez->dims(), (Dims3{64, 637, 1}));  // 637 samples x 64 traces
    EXPECT_EQ(ez->scalarType(), ScalarType::Float32);
    EXPECT_GT(ez->valueRange().max, 0.0);

    // As plain HDF5, the Fluent case holds 1-D and 2-D cell/face arrays of an unstructured mesh:
    // nothing reads as a volume by default, and the tree says what is there (readVolume reads it
    // through the Fluent CFF reader instead: FluentCffFileTest).
    const fs::path fluent = test::sharedData("cfd/fluent_room/room.cas.h5");
    const Hdf5Tree tree = listHdf5(fluent);
    EXPECT_EQ(tree.defaultVolume, "");
    const auto coords = std::find_if(tree.datasets.begin(), tree.datasets.end(), [](const Hdf5Dataset& d) { return d.path == "/meshes/1/nodes/coords/1"; });
    ASSERT_NE(coords, tree.datasets.end());
    EXPECT_EQ(coords->shape, (std::vector<std::uint64_t>{4565, 2}));
    EXPECT_EQ(coords->type, "float64");
    test::expectFileError([&] { readHdf5(fluent); }, fluent, "holds no dataset that reads as a volume by default");
}

TEST(Hdf5File, ChunkedCompressedDatasetWithGeometryAttributes) {
    test::TempDir dir;
    {
        H5Writer h5(dir / "a.h5");
        h5.group("/sim");
        h5.dataset("/sim/temperature", {3, 4, 5}, ramp(60), H5T_NATIVE_FLOAT, H5T_IEEE_F32BE, {2, 2, 5});
        h5.numbers("/sim", "spacing", {0.5, 0.25, 2.0});  // on the parent group: inherited
        h5.numbers("/sim/temperature", "origin", {1, 2, 3});
        h5.text("/sim/temperature", "unit", "degC");
        std::vector<std::uint64_t> big(8, std::uint64_t{1} << 40);
        h5.dataset("/sim/counts", {2, 2, 2}, big, H5T_NATIVE_UINT64, H5T_STD_U64LE);
    }
    const Hdf5Tree tree = listHdf5(dir / "a.h5");
    EXPECT_EQ(tree.defaultVolume, "/sim/counts");  // name order: counts before temperature
    const auto t = std::find_if(tree.datasets.begin(), tree.datasets.end(), [](const Hdf5Dataset& d) { return d.path == "/sim/temperature"; });
    ASSERT_NE(t, tree.datasets.end());
    EXPECT_EQ(t->layout, "chunked");
    EXPECT_EQ(t->chunk, (std::vector<std::uint64_t>{2, 2, 5}));
    EXPECT_EQ(t->filters, (std::vector<std::string>{"deflate"}));

    const auto v = readHdf5(dir / "a.h5", {.dataset = "/sim/temperature", .timeStep = std::nullopt, .progress = {}});
    EXPECT_EQ(v->dims(), (Dims3{5, 4, 3}));
    EXPECT_EQ(v->scalarType(), ScalarType::Float32);
    const auto got = v->values<float>();
    EXPECT_EQ(std::vector<float>(got.begin(), got.end()), ramp(60));
    EXPECT_EQ(v->spacing(), glm::dvec3(0.5, 0.25, 2.0));
    EXPECT_EQ(v->origin(), glm::dvec3(1, 2, 3));
    EXPECT_EQ(v->unit(), "degC");
    // 64-bit integers become float64.
    const auto counts = readHdf5(dir / "a.h5");
    EXPECT_EQ(counts->scalarType(), ScalarType::Float64);
    EXPECT_EQ(counts->values<double>()[3], std::ldexp(1.0, 40));
}

TEST(Hdf5File, NumberedSeriesAndFourDimensionalDatasetsAreTimeSeries) {
    test::TempDir dir;
    {
        H5Writer h5(dir / "s.h5");
        h5.group("/flow");
        for (int s = 0; s < 3; ++s) {
            char name[32];
            std::snprintf(name, sizeof name, "/flow/step_%d", s * 10);
            h5.dataset(name, {2, 3, 4}, ramp(24, 100.0f * static_cast<float>(s)), H5T_NATIVE_FLOAT, H5T_IEEE_F32LE);
            h5.numbers(name, "time", {0.5 * s});
        }
        h5.dataset("/movie", {2, 2, 3, 4}, ramp(48), H5T_NATIVE_FLOAT, H5T_IEEE_F32LE, {1, 2, 3, 4});
    }
    const Hdf5Tree tree = listHdf5(dir / "s.h5");
    ASSERT_EQ(tree.series.size(), 1u);
    EXPECT_EQ(tree.series[0].group, "/flow");
    EXPECT_EQ(tree.series[0].steps, (std::vector<std::string>{"/flow/step_0", "/flow/step_10", "/flow/step_20"}));
    EXPECT_EQ(tree.defaultVolume, "/flow");

    const auto series = readVolume(dir / "s.h5");
    EXPECT_EQ(series->name(), "flow");
    ASSERT_EQ(series->timeStepCount(), 3u);
    EXPECT_EQ(series->times(), (std::vector<double>{0.0, 0.5, 1.0}));
    EXPECT_EQ(series->values<float>(2)[0], 200.0f);
    const auto one = readVolume(dir / "s.h5", {.grid = "/flow", .timeStep = 1, .progress = {}});
    ASSERT_EQ(one->timeStepCount(), 1u);
    EXPECT_EQ(one->values<float>()[0], 100.0f);

    const auto movie = readVolume(dir / "s.h5", {.grid = "/movie", .timeStep = std::nullopt, .progress = {}});
    EXPECT_EQ(movie->dims(), (Dims3{4, 3, 2}));
    ASSERT_EQ(movie->timeStepCount(), 2u);
    EXPECT_EQ(movie->values<float>(1)[0], 0.25f * 24);
}

TEST(Hdf5File, RoundTripThroughTheWriterIsBitExact) {
    test::TempDir dir;
    const Volume volumes[] = {patterned(ScalarType::UInt8, "u8"),    patterned(ScalarType::Int8, "i8"),
                              patterned(ScalarType::UInt16, "u16"),  patterned(ScalarType::Int16, "i16"),
                              patterned(ScalarType::UInt32, "u32"),  patterned(ScalarType::Int32, "i32"),
                              patterned(ScalarType::Float32, "f32"), patterned(ScalarType::Float64, "f64", 3)};
    std::vector<const Volume*> list;
    for (const Volume& v : volumes) list.push_back(&v);
    writeHdf5(dir / "all.h5", list, "unit test");
    EXPECT_FALSE(fs::exists(dir / "all.h5.part"));
    for (const Volume& v : volumes) {
        SCOPED_TRACE(v.name());
        expectBitExact(v, *readHdf5(dir / "all.h5", {.dataset = v.name(), .timeStep = std::nullopt, .progress = {}}));
    }
    const Hdf5Tree tree = listHdf5(dir / "all.h5");
    const auto f64 = std::find_if(tree.series.begin(), tree.series.end(), [](const Hdf5Series& s) { return s.group == "/f64"; });
    ASSERT_NE(f64, tree.series.end());
    EXPECT_EQ(f64->steps.size(), 3u);
}

TEST(Hdf5File, EveryBadInputGivesAClearError) {
    test::TempDir dir;
    {
        H5Writer h5(dir / "ok.h5");
        h5.dataset("/volume", {3, 4, 5}, ramp(60), H5T_NATIVE_FLOAT, H5T_IEEE_F32LE);
        h5.group("/empty");
        const hid_t type = H5Tcopy(H5T_C_S1);
        H5Tset_size(type, 8);
        h5.dataset("/names", {2}, std::vector<char>(16, 'a'), type, type);
        H5Tclose(type);
        const hsize_t zero = 0;
        const hid_t space = H5Screate_simple(1, &zero, nullptr);
        H5Dclose(H5Dcreate2(h5.id(), "/nothing", H5T_NATIVE_FLOAT, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
        H5Sclose(space);
        h5.dataset("/five", {1, 1, 1, 1, 2}, std::vector<float>{1, 2}, H5T_NATIVE_FLOAT, H5T_IEEE_F32LE);
    }
    const std::string good = test::readFile(dir / "ok.h5");
    test::writeFile(dir / "cut.h5", good.substr(0, good.size() / 3));
    test::writeFile(dir / "random.h5", "this is plain text with an .h5 extension");
    test::writeFile(dir / "empty.h5", "");
    const auto read = [&](const char* name, const std::string& dataset) {
        return [&dir, name, dataset] { readVolume(dir / name, {.grid = dataset, .timeStep = std::nullopt, .progress = {}}); };
    };
    test::expectFileError(read("empty.h5", ""), dir / "empty.h5", "file is empty");
    test::expectFileError(read("random.h5", ""), dir / "random.h5", "not a valid HDF5 file");
    test::expectFileError(read("cut.h5", ""), dir / "cut.h5", "cannot");
    test::expectFileError(read("ok.h5", "/missing"), dir / "ok.h5", "no dataset /missing (datasets: ");
    test::expectFileError(read("ok.h5", "/empty"), dir / "ok.h5", "/empty is a group, not a dataset");
    test::expectFileError(read("ok.h5", "/names"), dir / "ok.h5", "dataset /names has type string, not a number type");
    test::expectFileError(read("ok.h5", "/nothing"), dir / "ok.h5", "has shape (0)");
    test::expectFileError(read("ok.h5", "/five"), dir / "ok.h5", "bauvox reads 1-D to 4-D datasets");
    test::expectFileError([&] { readVolume(dir / "ok.h5", {.grid = "/volume", .timeStep = 2, .progress = {}}); }, dir / "ok.h5",
                          "has 1 time step(s); step 2 does not exist");
    {
        const test::ScopedMemoryLimit limit(100);
        test::expectFileError(read("ok.h5", "/volume"), dir / "ok.h5", "more than the memory limit");
    }
}
