// The reader process (ReaderProcess.hpp): what comes back equals an in-process read, and every
// way a read can go wrong in the child (crash, limit, timeout, cancel) is one clean error.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include <openvdb/openvdb.h>

#include "DamagedFiles.hpp"
#include "ImporterTestSupport.hpp"
#include "MeshTestSupport.hpp"
#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "bauvox/importers/MeasurementImport.hpp"
#include "bauvox/importers/MeshImporter.hpp"
#include "bauvox/importers/ReaderProcess.hpp"
#include "bauvox/importers/ReaderProtocol.hpp"
#include "bauvox/importers/SceneLoader.hpp"
#include "bauvox/importers/VolumeReader.hpp"
#include "bauvox/importers/VolumeWriter.hpp"

#if defined(__has_feature)
#define BAUVOX_HAS_ADDRESS_SANITIZER __has_feature(address_sanitizer)
#else
#define BAUVOX_HAS_ADDRESS_SANITIZER 0
#endif

extern char** environ;

using namespace bauvox;
using namespace bauvox::importers;
namespace fs = std::filesystem;

namespace {

/// A volume whose every piece of metadata differs from the defaults.
Volume describedVolume() {
    Volume v({5, 4, 3}, ScalarType::Float32, 2);
    for (std::size_t s = 0; s < 2; ++s) {
        auto values = v.mutableValues<float>(s);
        for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(i) * 0.25f + static_cast<float>(s) * 100.0f;
    }
    v.mutableValues<float>(1)[7] = std::nanf("");
    v.setName("air temperature");
    v.setUnit("degC");
    v.setTimes({0.5, 1.75});
    v.setSpacing({0.1, 0.2, 0.3});
    v.setOrigin({-1.0, 2.0, 3.5});
    const double c = std::cos(0.3), s = std::sin(0.3);
    v.setDirection(glm::dmat3(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0));
    glm::dmat4 placement(1.0);
    placement[3] = glm::dvec4(10.0, -4.0, 2.5, 1.0);
    placement[0][0] = 2.0;
    v.setLocalToBuilding(placement);
    return v;
}

void expectSameVolume(const Volume& a, const Volume& b) {
    EXPECT_EQ(a.dims(), b.dims());
    EXPECT_EQ(a.scalarType(), b.scalarType());
    ASSERT_EQ(a.timeStepCount(), b.timeStepCount());
    EXPECT_EQ(a.name(), b.name());
    EXPECT_EQ(a.unit(), b.unit());
    EXPECT_EQ(a.times(), b.times());
    EXPECT_EQ(a.spacing(), b.spacing());
    EXPECT_EQ(a.origin(), b.origin());
    EXPECT_EQ(a.direction(), b.direction());
    EXPECT_EQ(a.localToBuilding(), b.localToBuilding());
    for (std::size_t s = 0; s < a.timeStepCount(); ++s) {
        ASSERT_EQ(a.bytes(s).size(), b.bytes(s).size());
        EXPECT_EQ(std::memcmp(a.bytes(s).data(), b.bytes(s).data(), a.bytes(s).size()), 0) << "step " << s;
    }
}

/// The reader executable bauvox starts (app/src/ReaderMain.cpp), built beside bauvox.
fs::path bauvoxReader() { return fs::path(BAUVOX_BINARY).parent_path() / "bauvox-reader"; }

/// Reads through the reader process (the bauvox-reader built with this test) for each test.
class ReaderProcess : public ::testing::Test {
protected:
    void SetUp() override {
        setReaderExecutable(bauvoxReader());
        // The fork server on, with a fresh chance to start (a test before may have failed it).
        setReaderServerEnabled(true);
        setReaderLimits({});
        folder_ = fs::temp_directory_path() / ("bauvox-reader-test-" + std::to_string(::getpid()));
        fs::create_directories(folder_);
    }
    void TearDown() override {
        setTrustedReads(false);
        setReaderExecutable({});
        setReaderLimits({});
        fs::remove_all(folder_);
    }
    fs::path folder_;
};

/// The error a read of @p file throws.
std::string readError(const fs::path& file, const VolumeReadOptions& options = {}) {
    try {
        readVolume(file, options);
    } catch (const FileError& e) {
        EXPECT_EQ(e.file(), file);
        return e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "not a FileError: " << e.what();
        return e.what();
    }
    ADD_FAILURE() << "no error reading " << file;
    return {};
}

/// The command line of process @p pid, its arguments joined by spaces; empty when it is gone or a
/// zombie (ended, waiting to be reaped: no longer running).
std::string runningCommandLine(long pid) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(stat, line)) return {};
    const std::size_t close = line.rfind(')');
    if (close == std::string::npos || close + 2 >= line.size() || line[close + 2] == 'Z' || line[close + 2] == 'X') return {};
    std::ifstream in("/proc/" + std::to_string(pid) + "/cmdline", std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (char& c : text) {
        if (c == '\0') c = ' ';
    }
    while (!text.empty() && text.back() == ' ') text.pop_back();
    return text;
}

/// After a read ended early: its child was killed and reaped, and this process has no other
/// child than the fork server it came from.
void expectTheChildIsGone(const ReaderStart& start) {
    if (start.serverPid == 0) {
        // fork + exec: bauvox itself reaped it.
        EXPECT_EQ(::waitpid(-1, nullptr, WNOHANG), -1);
        EXPECT_EQ(errno, ECHILD);
        return;
    }
    // The server reaped it before it reported the end, and the server runs on.
    EXPECT_EQ(::waitpid(-1, nullptr, WNOHANG), 0) << "the fork server is this process's only child, still running";
    EXPECT_EQ(readerServerPid(), start.serverPid);
    EXPECT_EQ(::kill(static_cast<pid_t>(start.childPid), 0), -1) << "child " << start.childPid << " still exists";
    EXPECT_EQ(errno, ESRCH);
}

/// A volume file for the fork server's tests.
fs::path smallVolumeFile(const fs::path& folder) {
    const Volume original = describedVolume();
    const Volume* list[] = {&original};
    const fs::path file = folder / "v.h5";
    writeVolumes(file, list, "test");
    return file;
}

}  // namespace

TEST(ReaderProtocol, VolumeHeaderCarriesEveryPieceOfMetadata) {
    const Volume original = describedVolume();
    reader::MessageWriter out;
    reader::writeVolumeHeader(out, original);
    reader::MessageReader in(out.bytes());
    const auto copy = reader::readVolumeHeader(in);
    EXPECT_TRUE(in.atEnd());
    // The header carries no voxels: fill them as the pipe does, then everything must match.
    for (std::size_t s = 0; s < original.timeStepCount(); ++s) {
        std::memcpy(copy->mutableBytes(s).data(), original.bytes(s).data(), original.bytes(s).size());
    }
    expectSameVolume(original, *copy);
}

TEST(ReaderProtocol, TruncatedOrBadHeadersAreRefused) {
    reader::MessageWriter out;
    reader::writeVolumeHeader(out, describedVolume());
    for (std::size_t cut = 0; cut < out.bytes().size(); cut += 7) {
        reader::MessageReader in(std::string_view(out.bytes()).substr(0, cut));
        EXPECT_THROW(reader::readVolumeHeader(in), reader::MalformedMessage) << cut;
    }
    std::string badType = out.bytes();
    badType[24] = 99;  // after the three dims: the scalar type
    reader::MessageReader in(badType);
    EXPECT_THROW(reader::readVolumeHeader(in), reader::MalformedMessage);
}

namespace {

/// A mesh with every kind of cell, a polyhedron, fields at both locations, one of them missing at
/// the second time, and skipped cells.
UnstructuredMesh describedMesh() {
    UnstructuredMesh m;
    for (int i = 0; i < 12; ++i) m.points.push_back({0.5 * i, std::sin(i), -0.25 * i});
    m.addCell(CellShape::Hexahedron, {0, 1, 2, 3, 4, 5, 6, 7});
    m.addCell(CellShape::Tetra, {8, 9, 10, 11});
    m.addCell(CellShape::Wedge, {0, 1, 2, 8, 9, 10});
    m.addCell(CellShape::Pyramid, {0, 1, 2, 3, 11});
    m.addPolyhedron({{0, 1, 2}, {0, 1, 8}, {1, 2, 8}, {0, 2, 8}});
    m.times = {0.5, 2.0};
    m.skippedCells = 3;
    m.fields.push_back({"T", FieldLocation::Cell, 1, {{1, 2, 3, 4, 5}, {6, 7, 8, 9, std::nanf("")}}});
    std::vector<float> velocity(12 * 3);
    for (std::size_t i = 0; i < velocity.size(); ++i) velocity[i] = 0.125f * static_cast<float>(i);
    m.fields.push_back({"U", FieldLocation::Point, 3, {velocity, {}}});
    return m;
}

/// What a ReaderChannel wrote (one result frame: 'R', a 64-bit length, the header; then the bulk
/// bytes), read back as the parent reads a reply.
class RecordedReply : public reader::ReplyStream {
public:
    explicit RecordedReply(std::string bytes) : bytes_(std::move(bytes)) {
        std::uint64_t length = 0;
        if (bytes_.size() < 9 || bytes_[0] != 'R') throw std::runtime_error("no result frame");
        std::memcpy(&length, bytes_.data() + 1, sizeof length);
        header_.emplace(std::string_view(bytes_).substr(9, static_cast<std::size_t>(length)));
        at_ = 9 + static_cast<std::size_t>(length);
    }
    reader::MessageReader& header() override { return *header_; }
    void bulk(std::span<std::byte> out) override {
        if (out.size() > bytes_.size() - at_) throw reader::MalformedMessage();
        if (!out.empty()) std::memcpy(out.data(), bytes_.data() + at_, out.size());
        at_ += out.size();
    }
    bool atEnd() const noexcept { return at_ == bytes_.size(); }

private:
    std::string bytes_;
    std::optional<reader::MessageReader> header_;
    std::size_t at_ = 0;
};

/// The bytes sendUnstructuredMesh writes for @p mesh.
std::string sentMesh(const UnstructuredMesh& mesh) {
    test::TempDir dir;
    const fs::path file = dir / "reply";
    const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd < 0) throw std::runtime_error(std::strerror(errno));
    reader::ReaderChannel channel(fd);
    reader::sendUnstructuredMesh(channel, mesh);
    ::close(fd);
    return test::readFile(file);
}

}  // namespace

TEST(ReaderProtocol, UnstructuredMeshRoundTripsWhole) {
    const UnstructuredMesh original = describedMesh();
    ASSERT_EQ(original.validate(), std::nullopt);
    RecordedReply reply(sentMesh(original));
    const UnstructuredMesh copy = reader::receiveUnstructuredMesh(reply);
    EXPECT_TRUE(reply.atEnd());
    EXPECT_TRUE(reply.header().atEnd());
    EXPECT_EQ(copy.validate(), std::nullopt);
    test::expectSameMesh(copy, original, "sent and received");
}

TEST(ReaderProtocol, BadUnstructuredMeshRepliesAreRefused) {
    const UnstructuredMesh original = describedMesh();
    const std::string sent = sentMesh(original);
    std::uint64_t headerLength = 0;
    std::memcpy(&headerLength, sent.data() + 1, sizeof headerLength);
    // Every cut of the header.
    for (std::uint64_t cut = 0; cut < headerLength; cut += 5) {
        std::string bytes = sent.substr(0, 9 + cut);
        std::memcpy(bytes.data() + 1, &cut, sizeof cut);
        RecordedReply reply(bytes);
        EXPECT_THROW(reader::receiveUnstructuredMesh(reply), reader::MalformedMessage) << cut;
    }
    // A cell shape that does not exist (the shapes follow the points in the bulk bytes).
    std::string badShape = sent;
    badShape[9 + headerLength + original.points.size() * sizeof(glm::dvec3)] = 9;
    RecordedReply badShapeReply(badShape);
    EXPECT_THROW(reader::receiveUnstructuredMesh(badShapeReply), reader::MalformedMessage);
    // Arrays beyond this process's cap are refused before anything is allocated.
    reader::MessageWriter header;
    header.u64(1);
    header.f64(0.0);
    header.u64(0);  // skipped cells
    header.u64(0);  // fields
    header.u64(std::uint64_t{1} << 40);  // points
    for (int i = 0; i < 7; ++i) header.u64(0);
    std::string huge(1, 'R');
    const std::uint64_t length = header.bytes().size();
    huge.append(reinterpret_cast<const char*>(&length), sizeof length);
    huge += header.bytes();
    setVolumeMemoryLimit(256u << 20);
    RecordedReply hugeReply(huge);
    EXPECT_THROW(reader::receiveUnstructuredMesh(hugeReply), LimitError);
    setVolumeMemoryLimit(0);
}

TEST_F(ReaderProcess, ReadsTheSameVolumeAsAnInProcessRead) {
    const Volume original = describedVolume();
    const Volume* list[] = {&original};
    for (const char* name : {"v.h5", "v.vdb"}) {
        SCOPED_TRACE(name);
        const fs::path file = folder_ / name;
        writeVolumes(file, list, "test");
        setTrustedReads(true);
        const auto direct = readVolume(file);
        setTrustedReads(false);
        ASSERT_TRUE(readsInReaderProcess());
        double lastFraction = -1.0;
        const auto isolated = readVolume(file, {.grid = {}, .timeStep = std::nullopt, .progress = [&](double f, std::string_view) {
                                                    lastFraction = f;
                                                    return true;
                                                }});
        expectSameVolume(*direct, *isolated);
        EXPECT_EQ(lastFraction, 1.0);
    }
    EXPECT_NE(lastReaderSandbox(), "");
}

TEST_F(ReaderProcess, FileErrorsComeBackUnchanged) {
    const fs::path file = test::writeFile(folder_ / "bad.nrrd", "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2\n\n");
    setTrustedReads(true);
    const std::string direct = readError(file);
    setTrustedReads(false);
    EXPECT_EQ(readError(file), direct);
    setTrustedReads(true);
    const std::string missing = readError(folder_ / "missing.vdb");
    setTrustedReads(false);
    EXPECT_EQ(readError(folder_ / "missing.vdb"), missing);
}

TEST_F(ReaderProcess, ModelsAndMeasurementsComeBackWhole) {
    // OBJ through Assimp (IFC++'s parallel conversion orders its output differently run to run).
    const fs::path ifc = test::writeFile(folder_ / "two.obj",
                                         "o first\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n"
                                         "o second\nv 5 0 0\nv 6 0 0\nv 5 1 2\nf 5 6 7\n");
    setTrustedReads(true);
    const Mesh direct = loadMesh(ifc);
    const MeasurementImport directCloud = importMeasurement(test::sharedData("pointcloud/bunny.pcd"), {});
    setTrustedReads(false);
    const Mesh isolated = loadMesh(ifc);
    EXPECT_EQ(isolated.positions, direct.positions);
    // Bytewise: a degenerate triangle's normal is NaN.
    ASSERT_EQ(isolated.normals.size(), direct.normals.size());
    EXPECT_EQ(std::memcmp(isolated.normals.data(), direct.normals.data(), direct.normals.size() * sizeof(glm::vec3)), 0);
    EXPECT_EQ(isolated.indices, direct.indices);
    ASSERT_EQ(isolated.parts.size(), direct.parts.size());
    for (std::size_t i = 0; i < direct.parts.size(); ++i) {
        EXPECT_EQ(isolated.parts[i].name, direct.parts[i].name);
        EXPECT_EQ(isolated.parts[i].type, direct.parts[i].type);
        EXPECT_EQ(isolated.parts[i].firstIndex, direct.parts[i].firstIndex);
        EXPECT_EQ(isolated.parts[i].propertySets.size(), direct.parts[i].propertySets.size());
    }
    const MeasurementImport cloud = importMeasurement(test::sharedData("pointcloud/bunny.pcd"), {});
    expectSameVolume(*directCloud.volume, *cloud.volume);
    EXPECT_EQ(cloud.report, directCloud.report);
}

TEST_F(ReaderProcess, TheHdf5LibraryCrashIsAnError) {
    const fs::path file = test::damagedHdf5(folder_);
    test::withPerturbedHeap();
    const std::string message = readError(file);
    EXPECT_NE(message.find("the HDF5 library crashed while reading it (SIGSEGV); the file is probably damaged"), std::string::npos) << message;
    // A child of the fork server (restarted for the new MALLOC_PERTURB_, if one ran before).
    EXPECT_TRUE(lastReaderStart().how.starts_with("fork server")) << lastReaderStart().how;
}

TEST_F(ReaderProcess, OpenVdbTrustingACorruptLengthIsAnError) {
    const fs::path file = test::damagedVdb(folder_);
    setReaderLimits({.memoryBytes = 256u << 20, .cpuSeconds = 0, .wallSeconds = 0});
    const std::string message = readError(file);
    EXPECT_NE(message.find(file.string() + ": "), std::string::npos) << message;
    EXPECT_EQ(message.find("crashed"), std::string::npos) << message;
}

TEST_F(ReaderProcess, BauvoxIsItsOwnReaderWithoutBauvoxReader) {
    // bauvox starts bauvox-reader when it lies beside it, else itself (`bauvox __reader`): both
    // hold the same jobs, the volume read and info's description among them.
    const fs::path file = folder_ / "v.h5";
    const Volume original = describedVolume();
    const Volume* list[] = {&original};
    writeVolumes(file, list, "test");
    setTrustedReads(true);
    const auto direct = readVolume(file);
    setTrustedReads(false);
    for (const fs::path& reader : {bauvoxReader(), fs::path(BAUVOX_BINARY)}) {
        SCOPED_TRACE(reader.string());
        setReaderExecutable(reader);
        expectSameVolume(*direct, *readVolume(file));
    }
    // The command line finds bauvox-reader itself: info's description is made there.
    const test::CommandResult info = test::runBauvox({"info", file.string(), "--json"});
    EXPECT_EQ(info.exitCode, 0) << info.err;
    EXPECT_NE(info.out.find("\"dims\":[5,4,3]"), std::string::npos) << info.out;
}

TEST_F(ReaderProcess, TheReaderWritesNothingOutsideItsPrivateFolder) {
    // A library parsing a hostile file must not be able to leave or change files: the reader
    // process may create files only in the read's private folder (Landlock, where the kernel has it).
    setReaderExecutable(BAUVOX_SANDBOX_PROBE);
    const fs::path input = test::writeFile(folder_ / "input.bin", "any");
    const fs::path kept = test::writeFile(folder_ / "kept.txt", "the user's data");
    const fs::path created = folder_ / "created.txt";
    const fs::path inTmp = fs::temp_directory_path() / ("bauvox-sandbox-probe-" + std::to_string(::getpid()));
    struct Attempt {
        std::string path;
        bool create;
    };
    const std::vector<Attempt> attempts = {{created.string(), true}, {kept.string(), false}, {inTmp.string(), true}, {"TMPDIR/scratch", true}};
    reader::MessageWriter request;
    request.u64(attempts.size());
    for (const Attempt& a : attempts) {
        request.text(a.path);
        request.flag(a.create);
    }
    std::vector<int> errors;
    reader::runReaderJob(input, "try-writes", request, {}, [&](reader::ReplyStream& reply) {
        const std::uint64_t n = reply.header().u64();
        for (std::uint64_t i = 0; i < n; ++i) errors.push_back(static_cast<int>(reply.header().u64()));
    });
    std::error_code ec;
    fs::remove(inTmp, ec);
    EXPECT_TRUE(lastReaderStart().how.starts_with("fork server")) << "the probe's own server: " << lastReaderStart().how;
    const std::string sandbox = lastReaderSandbox();
    if (sandbox.starts_with("no Landlock")) GTEST_SKIP() << "the kernel gives the reader no file-system sandbox here: " << sandbox;
    ASSERT_EQ(errors.size(), attempts.size());
    EXPECT_EQ(errors[0], EACCES) << "creating a file beside the input: " << std::strerror(errors[0]);
    EXPECT_FALSE(fs::exists(created));
    EXPECT_EQ(errors[1], EACCES) << "truncating the user's file: " << std::strerror(errors[1]);
    EXPECT_EQ(test::readFile(kept), "the user's data");
    EXPECT_EQ(errors[2], EACCES) << "creating a file in the shared temporary folder: " << std::strerror(errors[2]);
    EXPECT_EQ(errors[3], 0) << "the private folder stays writable (TMPDIR for libraries' scratch files): " << std::strerror(errors[3]);
}

TEST_F(ReaderProcess, RunningOutOfMemoryIsAnError) {
#if defined(__SANITIZE_ADDRESS__) || BAUVOX_HAS_ADDRESS_SANITIZER
    // AddressSanitizer's allocator ends the process when the address-space limit refuses it a
    // mapping, instead of failing the allocation; the limit is checked by the normal build.
    GTEST_SKIP() << "an address-space limit cannot be tested under AddressSanitizer";
#endif
    // 512 MiB of voxels by the header, well within the cap; the reader process may use 64 MiB.
    const fs::path file = test::writeFile(folder_ / "big.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1024 1024 512\nencoding: gzip\n\n" +
                                                                    test::compress(std::string(4096, '\0'), true));
    setReaderLimits({.memoryBytes = 64u << 20, .cpuSeconds = 0, .wallSeconds = 0});
    const std::string message = readError(file);
    EXPECT_NE(message.find(file.string() + ": reading it needs more memory than the limit of 64 MiB"), std::string::npos) << message;
    EXPECT_TRUE(lastReaderStart().how.starts_with("fork server")) << lastReaderStart().how;
}

TEST_F(ReaderProcess, TheTimeLimitIsAnError) {
    const Volume original = describedVolume();
    const Volume* list[] = {&original};
    const fs::path file = folder_ / "v.h5";
    writeVolumes(file, list, "test");
    setReaderLimits({.memoryBytes = 0, .cpuSeconds = 0, .wallSeconds = 1e-6});
    EXPECT_NE(readError(file).find("took longer than the reader's time limit of 1e-06 s"), std::string::npos);
    const ReaderStart start = lastReaderStart();
    EXPECT_TRUE(start.how.starts_with("fork server")) << start.how;
    expectTheChildIsGone(start);
}

TEST_F(ReaderProcess, CancellingKillsTheChild) {
    const Volume original = describedVolume();
    const Volume* list[] = {&original};
    const fs::path file = folder_ / "v.h5";
    writeVolumes(file, list, "test");
    int calls = 0;
    const auto start = std::chrono::steady_clock::now();
    // The first call (before the child starts) lets it start; the next one cancels.
    EXPECT_THROW(readVolume(file, {.grid = {}, .timeStep = std::nullopt, .progress = [&](double, std::string_view) { return ++calls < 2; }}),
                 Cancelled);
    EXPECT_EQ(calls, 2);
    // Killed and reaped: only the fork server is left.
    const ReaderStart started = lastReaderStart();
    EXPECT_TRUE(started.how.starts_with("fork server")) << started.how;
    expectTheChildIsGone(started);
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
}

TEST_F(ReaderProcess, SparseSceneGridComesBackAsTheSameBricks) {
    // A grid the sparse-grid rule keeps as bricks (its 30007 x 9 x 5 box, 5.2 MiB, is over a 4 MiB cap; its bricks take about 1 MiB): its
    // bricks travel from the one child that looked at its shape (job vdb-layer-grid), equal to a trusted read.
    openvdb::initialize();
    auto grid = openvdb::FloatGrid::create(-1.0f);
    grid->setName("pair");
    for (int x = -3; x <= 3; ++x) {
        grid->getAccessor().setValueOn(openvdb::Coord(x, 1, 2), static_cast<float>(x) * 0.5f);
        grid->getAccessor().setValueOn(openvdb::Coord(30000 + x, -2, 3), std::nanf(""));
    }
    grid->getAccessor().setValueOn(openvdb::Coord(1000, 6, 6), 7.0f);
    const fs::path file = folder_ / "pair.vdb";
    {
        openvdb::io::File out(file.string());
        out.write({grid});
    }
    test::ScopedMemoryLimit cap(std::uint64_t{4} << 20);
    setTrustedReads(true);
    const LayerGrid direct = readLayerGrid(file, "pair");
    setTrustedReads(false);
    ASSERT_TRUE(readsInReaderProcess());
    const LayerGrid isolated = readLayerGrid(file, "pair");
    ASSERT_NE(direct.bricks, nullptr);
    ASSERT_NE(isolated.bricks, nullptr);
    EXPECT_EQ(isolated.volume, nullptr);
    const BrickedVolume& a = *direct.bricks;
    const BrickedVolume& b = *isolated.bricks;
    ASSERT_EQ(b.dims(), a.dims());
    EXPECT_EQ(b.scalarType(), a.scalarType());
    EXPECT_EQ(b.name(), a.name());
    EXPECT_EQ(b.indexToLocal(), a.indexToLocal());
    EXPECT_EQ(b.localToBuilding(), a.localToBuilding());
    EXPECT_EQ(b.storedBrickCount(), a.storedBrickCount());
    EXPECT_GT(a.storedBrickCount(), 0u);
    EXPECT_EQ(b.storedBytes(), a.storedBytes());
    for (std::uint64_t z = 0; z < a.dims()[2]; ++z)
        for (std::uint64_t y = 0; y < a.dims()[1]; ++y)
            for (std::uint64_t x = 0; x < a.dims()[0]; ++x) {
                const double va = a.valueAt(x, y, z), vb = b.valueAt(x, y, z);
                ASSERT_TRUE(std::memcmp(&va, &vb, sizeof va) == 0) << x << ", " << y << ", " << z;
            }
    // A small grid is read densely, through the child as before.
    test::ScopedMemoryLimit wide(std::uint64_t{64} << 20);
    const LayerGrid dense = readLayerGrid(file, "pair");
    ASSERT_NE(dense.volume, nullptr);
    EXPECT_EQ(dense.bricks, nullptr);
    ASSERT_EQ(dense.volume->dims(), a.dims());
    EXPECT_EQ(dense.volume->indexToLocal(), a.indexToLocal());
    EXPECT_EQ(dense.volume->valueAt(1003, 8, 4), 7.0) << "voxel (1000, 6, 6) of a box from (-3, -2, 2)";
    EXPECT_EQ(a.valueAt(1003, 8, 4), 7.0);
}

TEST_F(ReaderProcess, ALayerGridReadReportsProgressAndCanBeCancelled) {
    openvdb::initialize();
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setName("ramp");
    for (int x = 0; x < 40; ++x) grid->getAccessor().setValueOn(openvdb::Coord(x, x % 7, x % 5), static_cast<float>(x));
    const fs::path file = folder_ / "ramp.vdb";
    {
        openvdb::io::File out(file.string());
        out.write({grid});
    }
    ASSERT_TRUE(readsInReaderProcess());
    int calls = 0;
    const LayerGrid read = readLayerGrid(file, "ramp", [&](double fraction, std::string_view) {
        EXPECT_GE(fraction, 0.0);
        EXPECT_LE(fraction, 1.0);
        ++calls;
        return true;
    });
    ASSERT_NE(read.volume, nullptr);
    EXPECT_GT(calls, 0) << "the read through the child reports its progress";
    EXPECT_THROW(readLayerGrid(file, "ramp", [](double, std::string_view) { return false; }), Cancelled);
    expectTheChildIsGone(lastReaderStart());
}

// --- the fork server ---------------------------------------------------------------------------

TEST_F(ReaderProcess, ReadsForkTheirChildrenFromOneServer) {
    const fs::path file = smallVolumeFile(folder_);
    setTrustedReads(true);
    const auto direct = readVolume(file);
    setTrustedReads(false);
    // The first read from a thread that then ends: the server must outlive the thread that
    // started it (PR_SET_PDEATHSIG fires when that thread ends).
    ReaderStart first;
    std::thread reader([&] {
        expectSameVolume(*direct, *readVolume(file));
        first = lastReaderStart();
    });
    reader.join();
    expectSameVolume(*direct, *readVolume(file));
    const ReaderStart second = lastReaderStart();
    EXPECT_TRUE(first.how.starts_with("fork server")) << first.how;
    EXPECT_EQ(second.how, "fork server");
    EXPECT_GT(first.serverPid, 0);
    EXPECT_EQ(second.serverPid, first.serverPid) << "one server";
    EXPECT_EQ(readerServerPid(), first.serverPid);
    EXPECT_NE(second.childPid, first.childPid) << "each read its own child";
    EXPECT_NE(first.childPid, first.serverPid);
    EXPECT_NE(runningCommandLine(first.serverPid).find("bauvox-reader __reader-server " + std::to_string(::getpid())), std::string::npos)
        << runningCommandLine(first.serverPid);
    // The sandbox is the same as a fork + exec child's.
    EXPECT_FALSE(lastReaderSandbox().empty());
}

TEST_F(ReaderProcess, AKilledServerIsRestartedForTheNextRead) {
    const fs::path file = smallVolumeFile(folder_);
    setTrustedReads(true);
    const auto direct = readVolume(file);
    setTrustedReads(false);
    expectSameVolume(*direct, *readVolume(file));
    const long killed = lastReaderStart().serverPid;
    ASSERT_GT(killed, 0);
    ASSERT_EQ(::kill(static_cast<pid_t>(killed), SIGKILL), 0);
    expectSameVolume(*direct, *readVolume(file));
    const ReaderStart after = lastReaderStart();
    EXPECT_TRUE(after.how.starts_with("fork server (restarted: the previous one (pid " + std::to_string(killed) + ") failed")) << after.how;
    EXPECT_NE(after.how.find("it ended: SIGKILL"), std::string::npos) << after.how;
    EXPECT_GT(after.serverPid, 0);
    EXPECT_NE(after.serverPid, killed);
    EXPECT_EQ(runningCommandLine(killed), "") << "the killed server was reaped";
}

TEST_F(ReaderProcess, AServerThatDiesMidReadEndsTheReadWithAClearError) {
    // The probe's "hold" job reports half its progress, then takes 30 s.
    setReaderExecutable(BAUVOX_SANDBOX_PROBE);
    const fs::path input = test::writeFile(folder_ / "input.bin", "any");
    long child = 0;
    long killed = 0;
    const auto start = std::chrono::steady_clock::now();
    try {
        reader::runReaderJob(
            input, "hold", reader::MessageWriter(),
            [&](double fraction, std::string_view) {
                if (fraction == 0.5 && killed == 0) {
                    child = lastReaderStart().childPid;
                    killed = readerServerPid();
                    ::kill(static_cast<pid_t>(killed), SIGKILL);
                }
                return true;
            },
            [](reader::ReplyStream&) { ADD_FAILURE() << "the child died with its server: no result"; });
        ADD_FAILURE() << "no error";
    } catch (const FileError& e) {
        EXPECT_EQ(std::string(e.what()), input.string() + ": the reader process ended without a result: the fork server it came from ended");
    }
    ASSERT_GT(killed, 0);
    EXPECT_GT(child, 0);
    EXPECT_NE(child, killed);
    // The child died with the server (PR_SET_PDEATHSIG), long before its 30 s.
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));
    // The next read starts a new server.
    setReaderExecutable(bauvoxReader());
    EXPECT_EQ(readVolume(smallVolumeFile(folder_))->dims(), (Dims3{5, 4, 3}));
    EXPECT_TRUE(lastReaderStart().how.starts_with("fork server")) << lastReaderStart().how;
    EXPECT_NE(lastReaderStart().serverPid, killed);
}

TEST_F(ReaderProcess, AServerThatCannotStartFallsBackToForkAndExec) {
    // A reader executable that knows `__reader` but not `__reader-server` (an older build).
    const fs::path script = test::writeFile(folder_ / "old-reader", "#!/bin/sh\nif [ \"$1\" = __reader ]; then exec \"" +
                                                                        bauvoxReader().string() + "\" __reader; fi\nexit 2\n");
    fs::permissions(script, fs::perms::owner_all);
    setReaderExecutable(script);
    const fs::path file = smallVolumeFile(folder_);
    EXPECT_EQ(readVolume(file)->dims(), (Dims3{5, 4, 3}));
    const ReaderStart start = lastReaderStart();
    EXPECT_EQ(start.how, "fork + exec per read (the fork server could not start: its socket closed (it ended: exit status 2))");
    EXPECT_EQ(start.serverPid, 0);
    EXPECT_GT(start.childPid, 0);
    // And the next read does not try again.
    EXPECT_EQ(readVolume(file)->dims(), (Dims3{5, 4, 3}));
    EXPECT_EQ(lastReaderStart().how, start.how);
    EXPECT_EQ(readerServerPid(), 0);
}

TEST_F(ReaderProcess, TheServerCanBeTurnedOff) {
    const fs::path file = smallVolumeFile(folder_);
    setReaderServerEnabled(false);
    EXPECT_EQ(readVolume(file)->dims(), (Dims3{5, 4, 3}));
    EXPECT_EQ(lastReaderStart().how, "fork + exec per read (the fork server is off)");
    EXPECT_EQ(readerServerPid(), 0);
    setReaderServerEnabled(true);
}

/// The other half of AParentThatEndsLeavesNoServerBehind: run as a child of that test, it reads
/// a file through the reader process, prints its fork server's pid and waits to be killed.
TEST(ReaderServerParent, ReadsAndWaits) {
    const char* file = std::getenv("BAUVOX_TEST_READ_AND_WAIT");
    if (!file) GTEST_SKIP() << "run by ReaderProcess.AParentThatEndsLeavesNoServerBehind";
    setReaderExecutable(bauvoxReader());
    (void)readVolume(file);
    std::printf("server %ld\n", lastReaderStart().serverPid);
    std::fflush(stdout);
    // Killed long before this ends (a bound, should the test that runs it fail first).
    std::this_thread::sleep_for(std::chrono::seconds(60));
}

TEST_F(ReaderProcess, AParentThatEndsLeavesNoServerBehind) {
    const fs::path file = smallVolumeFile(folder_);
    int out[2];
    ASSERT_EQ(::pipe(out), 0);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&actions, out[0]);
    std::string self = fs::read_symlink("/proc/self/exe").string();
    std::string filter = "--gtest_filter=ReaderServerParent.ReadsAndWaits";
    char* argv[] = {self.data(), filter.data(), nullptr};
    ::setenv("BAUVOX_TEST_READ_AND_WAIT", file.c_str(), 1);
    pid_t parent = 0;
    const int spawned = ::posix_spawn(&parent, self.c_str(), &actions, nullptr, argv, environ);
    ::unsetenv("BAUVOX_TEST_READ_AND_WAIT");
    posix_spawn_file_actions_destroy(&actions);
    ::close(out[1]);
    ASSERT_EQ(spawned, 0);
    // Killed and reaped however this test ends.
    struct Reaper {
        pid_t pid;
        ~Reaper() {
            if (pid > 0) {
                ::kill(pid, SIGKILL);
                ::waitpid(pid, nullptr, 0);
            }
        }
    } reaper{parent};
    // Its output up to the server's pid.
    std::string text;
    char c = 0;
    long server = 0;
    while (::read(out[0], &c, 1) == 1) {
        text += c;
        if (c != '\n') continue;
        if (text.rfind("server ", 0) == 0 || text.find("\nserver ") != std::string::npos) break;
    }
    ::close(out[0]);
    if (const std::size_t at = text.rfind("server "); at != std::string::npos) server = std::strtol(text.c_str() + at + 7, nullptr, 10);
    ASSERT_GT(server, 0) << text;
    const std::string serverCommand = "bauvox-reader __reader-server " + std::to_string(parent);
    EXPECT_NE(runningCommandLine(server).find(serverCommand), std::string::npos) << "the server runs while its parent does";
    ::kill(parent, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(parent, &status, 0), parent);
    reaper.pid = 0;
    // The server sees its socket close (and PR_SET_PDEATHSIG): it ends within moments.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (runningCommandLine(server).find(serverCommand) != std::string::npos && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_EQ(runningCommandLine(server).find(serverCommand), std::string::npos) << "the server outlived its parent";
}
