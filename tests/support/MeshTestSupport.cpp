#include "MeshTestSupport.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "bauvox/importers/ReaderProcess.hpp"

namespace bauvox::test {

void expectSameMesh(const importers::UnstructuredMesh& actual, const importers::UnstructuredMesh& expected, const std::string& context) {
    EXPECT_EQ(actual.points, expected.points) << context;
    EXPECT_EQ(actual.shapes, expected.shapes) << context;
    EXPECT_EQ(actual.cellOffsets, expected.cellOffsets) << context;
    EXPECT_EQ(actual.cellPoints, expected.cellPoints) << context;
    EXPECT_EQ(actual.polyFaceOffsets, expected.polyFaceOffsets) << context;
    EXPECT_EQ(actual.polyFaces, expected.polyFaces) << context;
    EXPECT_EQ(actual.faceOffsets, expected.faceOffsets) << context;
    EXPECT_EQ(actual.facePoints, expected.facePoints) << context;
    EXPECT_EQ(actual.times, expected.times) << context;
    EXPECT_EQ(actual.skippedCells, expected.skippedCells) << context;
    ASSERT_EQ(actual.fields.size(), expected.fields.size()) << context;
    for (std::size_t f = 0; f < expected.fields.size(); ++f) {
        const importers::UnstructuredField& a = actual.fields[f];
        const importers::UnstructuredField& e = expected.fields[f];
        EXPECT_EQ(a.name, e.name) << context;
        EXPECT_EQ(a.location, e.location) << context << " field " << e.name;
        EXPECT_EQ(a.components, e.components) << context << " field " << e.name;
        ASSERT_EQ(a.steps.size(), e.steps.size()) << context << " field " << e.name;
        for (std::size_t s = 0; s < e.steps.size(); ++s) {
            ASSERT_EQ(a.steps[s].size(), e.steps[s].size()) << context << " field " << e.name << " step " << s;
            // Bit for bit (NaN included); an empty step's data() may be null, which memcmp must not get.
            if (e.steps[s].empty()) continue;
            EXPECT_EQ(std::memcmp(a.steps[s].data(), e.steps[s].data(), e.steps[s].size() * sizeof(float)), 0)
                << context << " field " << e.name << " step " << s;
        }
    }
}

ThroughTheReaderProcess::ThroughTheReaderProcess(bool trusted) {
    importers::setReaderExecutable(BAUVOX_BINARY);
    importers::setTrustedReads(trusted);
}

ThroughTheReaderProcess::~ThroughTheReaderProcess() {
    importers::setTrustedReads(false);
    importers::setReaderExecutable({});
}

}  // namespace bauvox::test
