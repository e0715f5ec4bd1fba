// A corpus of bad files for every reader bauvox has, generated here from a valid file (written by
// the test, a seed from tests/fuzz/corpus, or a small real file from ../shared/data): truncations
// at several offsets, flipped header bytes, absurd dims and counts, a wrong magic with the right
// extension, an empty file. Each must end in a clean bauvox::Error whose message names the file
// and quotes nothing raw. One row per reader (kReaders): adding a reader adds a row.
//
// Rows whose library crashes in-process on damaged files (libhdf5, OpenVDB, VTK: docs/fuzzing.md)
// run through the reader process, where a crash is the clean "the X library crashed" error.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "FluentCffTestFiles.hpp"
#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "bauvox/importers/DztFile.hpp"
#include "bauvox/importers/GprSurvey.hpp"
#include "bauvox/importers/MeasurementImport.hpp"
#include "bauvox/importers/MeshImporter.hpp"
#include "bauvox/importers/PointCloudReader.hpp"
#include "bauvox/importers/ReaderProcess.hpp"
#include "bauvox/importers/SensorGrid.hpp"
#include "bauvox/importers/VolumeReader.hpp"
#include "bauvox/importers/VolumeWriter.hpp"
#include "bauvox/registration/ControlPointReader.hpp"

using namespace bauvox;
namespace fs = std::filesystem;

namespace {

/// One damaged copy of a valid file.
struct Variant {
    std::string label;
    std::string bytes;
    /// False where the damage may leave a valid file (a flipped byte in a comment, the last byte
    /// of a text file, half of a list that has no count).
    bool mustFail = true;
};

/// How to make damaged copies of one reader's valid file and how to read them.
struct BadFileReader {
    std::string name;  ///< gtest's parameter name
    std::string fileName;  ///< with the right extension
    /// The valid bytes; may write the files it refers to into the folder.
    std::function<std::string(const fs::path& folder)> valid;
    std::function<void(const fs::path& file)> read;
    /// The header's length: where truncations and flips go.
    std::size_t headerBytes = 64;
    /// The absurd dims and counts this format can express (edits of the valid bytes).
    std::function<std::vector<Variant>(const std::string& valid)> absurd = {};
    /// The format knows its length (counts, sizes): a cut in its data is an error.
    bool knowsItsLength = true;
    /// The last byte may be one the reader does not need (a text file's final newline).
    bool textual = true;
    /// The format starts with a signature (binary STL's 80-byte header is free text).
    bool hasMagic = true;
    /// The library crashes in-process on damaged files: read through the reader process.
    bool inReaderProcess = false;
};

/// 2^31, 2^62, a negative count and a number beyond a double, as text.
const std::vector<std::string> kAbsurdNumbers{"2147483648", "4611686018427387904", "-4", "1e400"};

/// For text formats: each (field as in the valid file, the same with {} for the number) becomes
/// one variant per absurd number.
/// @p negativeIsValid: the format gives negative numbers a meaning (OBJ's relative indices).
std::function<std::vector<Variant>(const std::string&)> textFields(std::vector<std::pair<std::string, std::string>> fields,
                                                                   bool negativeIsValid = false) {
    return [fields, negativeIsValid](const std::string& valid) {
        std::vector<Variant> out;
        for (const auto& [original, pattern] : fields) {
            const std::size_t at = valid.find(original);
            if (at == std::string::npos) throw std::logic_error("no \"" + original + "\" in the valid file");
            for (const std::string& number : kAbsurdNumbers) {
                std::string replacement = pattern;
                replacement.replace(replacement.find("{}"), 2, number);
                std::string bytes = valid;
                bytes.replace(at, original.size(), replacement);
                out.push_back({replacement, bytes, !(negativeIsValid && number[0] == '-')});
            }
        }
        return out;
    };
}

template <class T> std::string patched(std::string bytes, std::size_t at, T value) {
    if (at + sizeof value > bytes.size()) throw std::logic_error("patch beyond the file");
    std::memcpy(bytes.data() + at, &value, sizeof value);
    return bytes;
}

/// For binary formats: the unsigned field of type T at @p at set to its absurd values.
template <class T> std::vector<Variant> binaryField(const std::string& valid, std::size_t at, const std::string& what) {
    std::vector<Variant> out;
    std::vector<T> values;
    if constexpr (sizeof(T) >= 8) {
        values = {T(1) << 31, T(1) << 62, static_cast<T>(-4)};
    } else if constexpr (sizeof(T) == 4) {
        values = {T(1u) << 31, static_cast<T>(-4)};
    } else {
        values = {T(0x8000), static_cast<T>(-4)};
    }
    for (const T v : values) out.push_back({what + " = " + std::to_string(v), patched(valid, at, v)});
    return out;
}

std::string sourceFile(const std::string& relative) { return test::readFile(fs::path(BAUVOX_SOURCE_DIR) / relative); }

/// A 13 x 11 x 7 volume written by bauvox's own writer (.h5 or .vdb).
std::string writtenVolume(const fs::path& folder, const std::string& name) {
    auto volume = test::constantVolume({13, 11, 7}, 2.5f, 0.5);
    volume->setName("density");
    const Volume* volumes[] = {volume.get()};
    const fs::path file = folder / ("written-" + name);
    importers::writeVolumes(file, volumes, "small.nrrd");
    return test::readFile(file);
}

/// The HDF5 dataspace of a 13 x 11 x 7 volume (stored slowest first: 7, 11, 13) with its first
/// dimension made absurd.
std::vector<Variant> hdf5Dims(const std::string& valid) {
    std::string dims(24, '\0');
    const std::uint64_t values[] = {7, 11, 13};
    std::memcpy(dims.data(), values, sizeof values);
    const std::size_t at = valid.find(dims);
    if (at == std::string::npos) throw std::logic_error("no 7 x 11 x 13 dataspace in the HDF5 file");
    return binaryField<std::uint64_t>(valid, at, "dataspace dimension");
}

/// The "source_file" metadata string's length in bauvox's OpenVDB file.
std::vector<Variant> vdbLengths(const std::string& valid) {
    const std::string entry = std::string("source_file") + std::string("\x06\0\0\0string", 10);
    const std::size_t at = valid.find(entry);
    if (at == std::string::npos) throw std::logic_error("no source_file metadata in the VDB file");
    std::vector<Variant> out = binaryField<std::uint32_t>(valid, at + entry.size(), "metadata string length");
    // The file's grid count, after the header (magic, version, library versions, flag, UUID) and
    // the file's metadata; its name length right before "source_file".
    for (Variant& v : binaryField<std::uint32_t>(valid, at - 4, "metadata name length")) out.push_back(std::move(v));
    return out;
}

const fs::path kRoomCfd = "cfd/fluent_room";

/// A legacy unstructured grid of one hexahedron with a cell field.
constexpr const char* kOneHexahedron =
    "# vtk DataFile Version 3.0\nhex\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 8 float\n"
    "0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\nCELLS 1 9\n8 0 1 2 3 4 5 6 7\nCELL_TYPES 1\n12\n"
    "CELL_DATA 1\nSCALARS T float 1\nLOOKUP_TABLE default\n21.5\n";

std::vector<BadFileReader> readers() {
    using importers::readVolume;
    const auto readAsVolume = [](const fs::path& f) { readVolume(f, {}); };
    const auto importAsMeasurement = [](const fs::path& f) {
        importers::MeasurementImportOptions options;
        options.relativePermittivity = 6.0;  // the gprMax output does not give the wave velocity
        importers::importMeasurement(f, options);
    };
    const auto readCloud = [](const fs::path& f) { importers::readPointCloud(f); };
    const auto loadAsMesh = [](const fs::path& f) { importers::loadMesh(f); };
    return {
        {.name = "Nrrd", .fileName = "volume.nrrd", .valid = [](const fs::path&) { return sourceFile("tests/fuzz/corpus/nrrd/raw.nrrd"); },
         .read = readAsVolume, .headerBytes = 99,
         .absurd = textFields({{"sizes: 4 3 2", "sizes: {} 3 2"}, {"dimension: 3", "dimension: {}"}}), .textual = false},
        {.name = "NrrdAscii", .fileName = "ascii.nrrd", .valid = [](const fs::path&) { return sourceFile("tests/fuzz/corpus/nrrd/ascii.nrrd"); },
         .read = readAsVolume, .headerBytes = 70, .absurd = textFields({{"sizes: 4 3 2", "sizes: 4 {} 2"}})},
        {.name = "MetaImage", .fileName = "volume.mha", .valid = [](const fs::path&) { return sourceFile("tests/fuzz/corpus/metaimage/local.mha"); },
         .read = readAsVolume, .headerBytes = 174,
         .absurd = textFields({{"DimSize = 4 3 2", "DimSize = 4 3 {}"}, {"NDims = 3", "NDims = {}"}}), .textual = false},
        {.name = "MetaImageDetached", .fileName = "HeadMRVolume.mhd",
         .valid = [](const fs::path& folder) {
             fs::copy_file(test::sharedData("volume/metaimage/HeadMRVolume.raw"), folder / "HeadMRVolume.raw");
             return test::readFile(test::sharedData("volume/metaimage/HeadMRVolume.mhd"));
         },
         .read = readAsVolume, .headerBytes = 200, .absurd = textFields({{"DimSize = 48 62 42", "DimSize = {} 62 42"}})},
        {.name = "VtkLegacy", .fileName = "grid.vtk", .valid = [](const fs::path&) { return sourceFile("tests/fuzz/corpus/vtk_legacy/structured_binary.vtk"); },
         .read = readAsVolume, .headerBytes = 100,
         .absurd = textFields({{"DIMENSIONS 3 3 2", "DIMENSIONS 3 {} 2"}, {"POINTS 18 float", "POINTS {} float"}, {"POINT_DATA 18", "POINT_DATA {}"}})},
        {.name = "VtkLegacyAscii", .fileName = "rectilinear.vtk", .valid = [](const fs::path&) { return sourceFile("tests/fuzz/corpus/vtk_legacy/rectilinear.vtk"); },
         .read = readAsVolume, .headerBytes = 150,
         .absurd = textFields({{"DIMENSIONS 4 3 2", "DIMENSIONS {} 3 2"}, {"X_COORDINATES 4", "X_COORDINATES {}"}, {"POINT_DATA 24", "POINT_DATA {}"}})},
        {.name = "VtkLegacyEverySection", .fileName = "sections.vtk",
         .valid = [](const fs::path&) { return sourceFile("tests/fuzz/corpus/vtk_legacy/points_ascii.vtk"); }, .read = readAsVolume,
         .headerBytes = 150, .absurd = textFields({{"DIMENSIONS 3 2 1", "DIMENSIONS {} 2 1"}, {"LOOKUP_TABLE t 2", "LOOKUP_TABLE t {}"}})},
        {.name = "Vti", .fileName = "image.vti", .valid = [](const fs::path&) { return sourceFile("tests/fuzz/corpus/vti/binary.vti"); },
         .read = readAsVolume, .headerBytes = 300,
         .absurd = textFields({{"WholeExtent=\"0 3 0 2 0 1\"", "WholeExtent=\"0 {} 0 2 0 1\""}, {"Piece Extent=\"0 3 0 2 0 1\"", "Piece Extent=\"0 3 0 {} 0 1\""}})},
        {.name = "RawSidecar", .fileName = "volume.json",
         .valid = [](const fs::path& folder) {
             test::writeFile(folder / "data.raw", std::string(16 * 16 * 16, '\x07'));
             return sourceFile("tests/fuzz/corpus/raw_sidecar/plain.json");
         },
         .read = readAsVolume, .headerBytes = 88, .absurd = textFields({{"\"dims\": [16, 16, 16]", "\"dims\": [16, {}, 16]"}})},
        {.name = "Hdf5", .fileName = "volume.h5", .valid = [](const fs::path& folder) { return writtenVolume(folder, "volume.h5"); },
         .read = readAsVolume, .headerBytes = 2048, .absurd = hdf5Dims, .textual = false, .inReaderProcess = true},
        {.name = "Vdb", .fileName = "volume.vdb", .valid = [](const fs::path& folder) { return writtenVolume(folder, "volume.vdb"); },
         // The last byte is not needed to read this tile-only grid (observed): cutting it reads.
         .read = readAsVolume, .headerBytes = 400, .absurd = vdbLengths, .inReaderProcess = true},
        {.name = "FluentCff", .fileName = "room.cas.h5",
         .valid = [](const fs::path& folder) {
             fs::copy_file(test::sharedData((kRoomCfd / "room.dat.h5").string()), folder / "room.dat.h5");
             return test::readFile(test::sharedData((kRoomCfd / "room.cas.h5").string()));
         },
         .read = readAsVolume, .headerBytes = 4096, .textual = false, .inReaderProcess = true},
        // A 3-D case of mixed cells and faces, written in Fluent's layout by the tests.
        {.name = "FluentCff3D", .fileName = "mixed.cas.h5",
         .valid = [](const fs::path& folder) {
             const test::fluent::Case mixed = test::fluent::mixedCase();
             test::fluent::write(mixed, test::fluent::linearFields(mixed), folder, "mixed");
             return test::readFile(folder / "mixed.cas.h5");
         },
         .read = readAsVolume, .headerBytes = 4096, .textual = false, .inReaderProcess = true},
        {.name = "VtkUnstructured", .fileName = "cells.vtk",
         .valid = [](const fs::path&) { return std::string(kOneHexahedron); },
         .read = readAsVolume, .headerBytes = 100,
         .absurd = textFields({{"POINTS 8 float", "POINTS {} float"}, {"CELLS 1 9", "CELLS {} 9"}, {"CELL_DATA 1", "CELL_DATA {}"}}),
         .inReaderProcess = true},
        // Time series: the index damaged, its one entry (the cell above) intact beside it.
        {.name = "ParaViewCollection", .fileName = "steps.pvd",
         .valid = [](const fs::path& folder) {
             test::writeFile(folder / "step0.vtk", kOneHexahedron);
             return std::string("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n"
                                "<DataSet timestep=\"0.5\" part=\"0\" file=\"step0.vtk\"/>\n</Collection>\n</VTKFile>\n");
         },
         // (The signature is the root element, not the first bytes.)
         .read = readAsVolume, .headerBytes = 100, .hasMagic = false, .inReaderProcess = true},
        {.name = "VtkFileSeries", .fileName = "steps.vtk.series",
         .valid = [](const fs::path& folder) {
             test::writeFile(folder / "step0.vtk", kOneHexahedron);
             return std::string(R"({"file-series-version": "1.0", "files": [{"name": "step0.vtk", "time": 0.5}]})");
         },
         .read = readAsVolume, .headerBytes = 60, .inReaderProcess = true},
        {.name = "Dzt", .fileName = "line.dzt",
         .valid = [](const fs::path&) { return test::readFile(test::sharedData("gpr/gssi_single/FILE____032.DZT")).substr(0, 1024 + 40 * 1024); },
         .read = [](const fs::path& f) { importers::readDzt(f); }, .headerBytes = 1024,
         .absurd = [](const std::string& valid) {
             // (rh_data is no count: a large one means one header block per channel, readgssi's rule.)
             std::vector<Variant> out = binaryField<std::uint16_t>(valid, 4, "rh_nsamp");
             for (Variant& v : binaryField<std::uint16_t>(valid, 52, "rh_nchan")) out.push_back(std::move(v));
             return out;
         },
         // rh_tag is 0x00FF in the format's description but 0x0700 in the real file: no signature.
         .textual = false, .hasMagic = false},
        {.name = "GprMax", .fileName = "bscan.out",
         .valid = [](const fs::path&) { return test::readFile(test::sharedData("gpr/gprmax_synthetic/cylinder_Bscan_2D.h5")); },
         .read = importAsMeasurement, .headerBytes = 4096, .textual = false, .inReaderProcess = true},
        {.name = "GprSurvey", .fileName = "survey.json", .valid = [](const fs::path&) { return sourceFile("tests/fuzz/corpus/survey_json/example.json"); },
         .read = [](const fs::path& f) { importers::readGprSurvey(f); }, .headerBytes = 200,
         .absurd = textFields({{"\"relative_permittivity\": 9", "\"relative_permittivity\": {}"}, {"\"max_depth\": 0.32", "\"max_depth\": {}"}})},
        {.name = "Ply", .fileName = "cloud.ply",
         .valid = [](const fs::path&) {
             return std::string("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                "property float intensity\nend_header\n") + std::string(3 * 16, '\x01');
         },
         .read = readCloud, .headerBytes = 140, .absurd = textFields({{"element vertex 3", "element vertex {}"}}), .textual = false},
        {.name = "Pcd", .fileName = "cloud.pcd",
         .valid = [](const fs::path&) {
             return std::string("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\n"
                                "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n0 0 0 1\n1 0 0 2\n0 1 0 3\n");
         },
         .read = readCloud, .headerBytes = 150,
         .absurd = textFields({{"POINTS 3", "POINTS {}"}, {"WIDTH 3", "WIDTH {}"}, {"SIZE 4 4 4 4", "SIZE 4 {} 4 4"}, {"COUNT 1 1 1 1", "COUNT {} 1 1 1"}})},
        {.name = "Xyz", .fileName = "cloud.xyz", .valid = [](const fs::path&) { return std::string("0 0 0 1\n1 0 0 2\n0 1 0 3\n1 1 0 4\n"); },
         .read = readCloud, .headerBytes = 16, .knowsItsLength = false},
        {.name = "Las", .fileName = "cloud.las", .valid = [](const fs::path&) { return test::readFile(test::sharedData("pointcloud/simple.las")); },
         .read = readCloud, .headerBytes = 227,
         .absurd = [](const std::string& valid) {
             std::vector<Variant> out = binaryField<std::uint32_t>(valid, 107, "legacy point count");
             for (Variant& v : binaryField<std::uint32_t>(valid, 96, "offset to point data")) out.push_back(std::move(v));
             for (Variant& v : binaryField<std::uint16_t>(valid, 105, "point record length")) out.push_back(std::move(v));
             return out;
         },
         .textual = false},
        {.name = "SensorGrid", .fileName = "room.ill",
         .valid = [](const fs::path& folder) {
             test::writeFile(folder / "room.pts", "0 0 0.8 0 0 1\n0.5 0 0.8 0 0 1\n0 0.5 0.8 0 0 1\n0.5 0.5 0.8 0 0 1\n");
             return std::string("#?RADIANCE\nNCOMP=1\nFORMAT=ascii\n\n1\t2\t3\n4\t5\t6\n7\t8\t9\n10\t11\t12\n");
         },
         .read = [](const fs::path& f) { importers::importSensorGrid(f, {}); }, .headerBytes = 36,
         .absurd = textFields({{"NCOMP=1", "NCOMP={}"}})},
        {.name = "ControlPointsCsv", .fileName = "points.csv",
         .valid = [](const fs::path&) {
             return std::string("name,local_x,local_y,local_z,building_x,building_y,building_z\nA,0,0,0,1,1,1\nB,1,0,0,2,1,1\nC,0,1,0,1,2,1\n");
         },
         .read = [](const fs::path& f) { registration::readControlPoints(f); }, .headerBytes = 62, .knowsItsLength = false},
        {.name = "ControlPointsJson", .fileName = "points.json",
         .valid = [](const fs::path&) {
             return std::string(R"({"model": "rigid", "control_points": [{"name": "A", "local": [0, 0, 0], "building": [1, 1, 1]},)"
                                R"( {"name": "B", "local": [1, 0, 0], "building": [2, 1, 1]}, {"name": "C", "local": [0, 1, 0], "building": [1, 2, 1]}]})");
         },
         .read = [](const fs::path& f) { registration::readControlPoints(f); }, .headerBytes = 40},
        {.name = "SceneJson", .fileName = "scene.json", .valid = [](const fs::path&) { return sourceFile("tests/fuzz/corpus/scene_json/example.json"); },
         .read = [](const fs::path& f) { readSceneFile(f); }, .headerBytes = 120,
         .absurd = textFields({{"\"size\": [800, 600]", "\"size\": [{}, 600]"}, {"\"fov_y_deg\": 66", "\"fov_y_deg\": {}"}})},
        {.name = "Obj", .fileName = "model.obj", .valid = [](const fs::path&) { return std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n"); },
         .read = loadAsMesh, .headerBytes = 16, .absurd = textFields({{"f 1 2 4", "f 1 {} 4"}}, true), .knowsItsLength = false},
        {.name = "Stl", .fileName = "model.stl",
         .valid = [](const fs::path&) {
             std::string bytes(80, ' ');
             const std::uint32_t count = 2;
             bytes.append(reinterpret_cast<const char*>(&count), 4);
             for (std::uint32_t t = 0; t < count; ++t) {
                 const float facet[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, static_cast<float>(t)};
                 bytes.append(reinterpret_cast<const char*>(facet), sizeof facet);
                 bytes.append(2, '\0');
             }
             return bytes;
         },
         .read = loadAsMesh, .headerBytes = 84, .absurd = [](const std::string& valid) { return binaryField<std::uint32_t>(valid, 80, "triangle count"); },
         .textual = false, .hasMagic = false},
        {.name = "Ifc", .fileName = "model.ifc", .valid = [](const fs::path&) { return test::readFile(test::sharedData("ifc/IfcOpenHouse_IFC4.ifc")); },
         .read = loadAsMesh, .headerBytes = 600},
    };
}

/// Every damaged copy of @p valid this row makes.
std::vector<Variant> damagedCopies(const BadFileReader& r, const std::string& valid) {
    std::vector<Variant> out;
    out.push_back({"empty file", ""});
    const std::size_t header = std::min(r.headerBytes, valid.size());
    for (const std::size_t at : {std::size_t{1}, std::min<std::size_t>(8, header / 2), header / 2, header - 1}) {
        out.push_back({"cut in the header at " + std::to_string(at), valid.substr(0, at), r.knowsItsLength});
    }
    out.push_back({"cut mid-data at " + std::to_string(valid.size() / 2), valid.substr(0, valid.size() / 2), r.knowsItsLength});
    out.push_back({"cut before the last byte", valid.substr(0, valid.size() - 1), r.knowsItsLength && !r.textual});
    std::string allFlipped = valid;
    for (int k = 1; k <= 4; ++k) {
        const std::size_t at = header * static_cast<std::size_t>(k) / 5;
        std::string bytes = valid;
        bytes[at] = static_cast<char>(bytes[at] ^ 0xFF);
        allFlipped[at] = bytes[at];
        out.push_back({"byte " + std::to_string(at) + " flipped", bytes, false});
    }
    out.push_back({"four header bytes flipped", allFlipped, false});
    out.push_back({"wrong magic", "QQQQ" + valid.substr(std::min<std::size_t>(4, valid.size())), r.hasMagic});
    if (r.absurd) {
        for (Variant& v : r.absurd(valid)) out.push_back(std::move(v));
    }
    return out;
}

/// Valid UTF-8 without control characters: what escapeForMessage makes of file content.
bool isCleanText(const std::string& s) {
    for (std::size_t i = 0; i < s.size();) {
        const auto c = static_cast<unsigned char>(s[i]);
        if (c < 0x20 || c == 0x7F) return false;
        const std::size_t length = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
        if (length == 0 || i + length > s.size()) return false;
        for (std::size_t k = 1; k < length; ++k) {
            if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return false;
        }
        i += length;
    }
    return true;
}

class BadFiles : public ::testing::TestWithParam<BadFileReader> {
protected:
    void SetUp() override {
        setVolumeMemoryLimit(256ull << 20);
        if (GetParam().inReaderProcess) {
            importers::setReaderExecutable(BAUVOX_BINARY);
            importers::setReaderLimits({.memoryBytes = 256ull << 20, .cpuSeconds = 60, .wallSeconds = 60});
        }
    }
    void TearDown() override {
        importers::setReaderExecutable({});
        importers::setReaderLimits({});
        setVolumeMemoryLimit(0);
    }
    test::TempDir dir;
};

/// gtest prints the row by its name (not its bytes).
void PrintTo(const BadFileReader& r, std::ostream* os) { *os << r.name; }

std::string nameOf(const testing::TestParamInfo<BadFileReader>& info) { return info.param.name; }

}  // namespace

TEST_P(BadFiles, EveryDamagedCopyEndsInACleanErrorNamingTheFile) {
    const BadFileReader& r = GetParam();
    const fs::path file = dir / r.fileName;
    const std::string valid = r.valid(dir.path());
    // The corpus is only as good as its valid file: it must read.
    test::writeFile(file, valid);
    ASSERT_NO_THROW(r.read(file)) << "the valid " << r.fileName << " does not read";
    int refused = 0;
    for (const Variant& v : damagedCopies(r, valid)) {
        test::writeFile(file, v.bytes);
        try {
            r.read(file);
            EXPECT_FALSE(v.mustFail) << r.fileName << ", " << v.label << ": read without an error";
        } catch (const Cancelled&) {
            ADD_FAILURE() << r.fileName << ", " << v.label << ": Cancelled";
        } catch (const Error& e) {
            ++refused;
            const std::string message = e.what();
            EXPECT_NE(message.find(file.string()), std::string::npos) << r.fileName << ", " << v.label << ": the message does not name the file: " << message;
            EXPECT_TRUE(isCleanText(message)) << r.fileName << ", " << v.label << ": raw bytes in the message: " << escapeForMessage(message, 400);
        } catch (const std::exception& e) {
            ADD_FAILURE() << r.fileName << ", " << v.label << ": escaped as " << typeid(e).name() << ": " << e.what();
        }
    }
    EXPECT_GT(refused, 0);
}

INSTANTIATE_TEST_SUITE_P(EveryReader, BadFiles, ::testing::ValuesIn(readers()), nameOf);
